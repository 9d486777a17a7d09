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
/* the routines are linked as onkm_NAME_*: a module name never takes a library's symbol */
#define stamp_checker_init onkm_stamp_checker_init
#define stamp_checker_on onkm_stamp_checker_on
#define stamp_checker_cycle onkm_stamp_checker_cycle
#define stamp_checker_off onkm_stamp_checker_off
#define stamp_checker_kill onkm_stamp_checker_kill
#define stamp_checker_error onkm_stamp_checker_error
#define stamp_checker_clear onkm_stamp_checker_clear
ONK_MODULE_DECLARE(stamp_checker);
/* the ports, typed: a pointer to the port's elements in the task's local table (to const
 * for an input), a scalar's being element [0]; _len is the element count, fixed at creation */
/* stamp: in-var double [64] */
static inline const double *stamp_checker_stamp(const onk_ctx *ctx) { return (const double *)ctx->port[stamp_checker_PORT_stamp]; }
static inline uint32_t stamp_checker_stamp_len(const onk_ctx *ctx) { return ctx->port_len[stamp_checker_PORT_stamp]; }
/* torn: out-var int32 scalar */
static inline int32_t *stamp_checker_torn(onk_ctx *ctx) { return (int32_t *)ctx->port[stamp_checker_PORT_torn]; }
static inline uint32_t stamp_checker_torn_len(const onk_ctx *ctx) { return ctx->port_len[stamp_checker_PORT_torn]; }
/* checked: out-var int32 scalar */
static inline int32_t *stamp_checker_checked(onk_ctx *ctx) { return (int32_t *)ctx->port[stamp_checker_PORT_checked]; }
static inline uint32_t stamp_checker_checked_len(const onk_ctx *ctx) { return ctx->port_len[stamp_checker_PORT_checked]; }
#ifdef __cplusplus
}
#endif
#endif
