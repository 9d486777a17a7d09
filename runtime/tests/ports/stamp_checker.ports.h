/* stamp_checker.ports.h - written by hand for the runtime's tests, in the form
 * onika generates from tests/parallel/modules/stamp_checker/stamp_checker.module.yaml */
#ifndef STAMP_CHECKER_PORTS_H
#define STAMP_CHECKER_PORTS_H
#include "onika.h"
#ifdef __cplusplus
extern "C" {
#endif
enum {
    stamp_checker_PORT_stamp = 0, /* in-var double [64] */
    stamp_checker_PORT_torn = 1, /* out-var int32 scalar */
    stamp_checker_PORT_checked = 2, /* out-var int32 scalar */
    stamp_checker_N_PORTS = 3
};
enum {
    stamp_checker_N_MODS = 0
};
#define stamp_checker_init onkm_stamp_checker_init
#define stamp_checker_on onkm_stamp_checker_on
#define stamp_checker_cycle onkm_stamp_checker_cycle
#define stamp_checker_off onkm_stamp_checker_off
#define stamp_checker_kill onkm_stamp_checker_kill
#define stamp_checker_error onkm_stamp_checker_error
#define stamp_checker_clear onkm_stamp_checker_clear
ONK_MODULE_DECLARE(stamp_checker);
#ifdef __cplusplus
}
#endif
#endif
