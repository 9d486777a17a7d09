#include "e171_omit_cycle.ports.h"
int e171_omit_cycle_init(onk_ctx *ctx) { (void)ctx; return ONK_OK; }
