/*
 * stub_main.c - what the generated main looks like; links prog_switch into a
 * runnable demo (build/onk_demo) for trying the command line by hand:
 *     build/onk_demo --mode dynamic --log demo.csv
 */
#include "stub.h"

int main(int argc, char **argv)
{
    return onk_main(&prog_switch, argc, argv);
}
