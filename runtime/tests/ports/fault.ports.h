/* fault.ports.h - written by hand for the runtime's tests, in the form
 * onika generates from modules/fault/fault.module.yaml */
#ifndef FAULT_PORTS_H
#define FAULT_PORTS_H
#include "onika.h"
#ifdef __cplusplus
extern "C" {
#endif
enum {
    fault_PORT_NDOF = 0, /* in-const int32 scalar */
    fault_PORT_x_in = 1, /* in-var double [NDOF] */
    fault_PORT_x_out = 2, /* out-var double [NDOF] */
    fault_N_PORTS = 3
};
enum {
    fault_MOD_kind = 0, /* string scalar */
    fault_MOD_at_cycle = 1, /* int32 scalar */
    fault_MOD_times = 2, /* int32 scalar */
    fault_MOD_elem = 3, /* int32 scalar */
    fault_MOD_busy = 4, /* double scalar */
    fault_MOD_clear_after = 5, /* int32 scalar */
    fault_MOD_recover = 6, /* bool scalar */
    fault_N_MODS = 7
};
/* the routines are linked as onkm_NAME_*: a module name never takes a library's symbol */
#define fault_init onkm_fault_init
#define fault_on onkm_fault_on
#define fault_cycle onkm_fault_cycle
#define fault_off onkm_fault_off
#define fault_kill onkm_fault_kill
#define fault_error onkm_fault_error
#define fault_clear onkm_fault_clear
ONK_MODULE_DECLARE(fault);
/* the ports, typed: a pointer to the port's elements in the task's local table (to const
 * for an input), a scalar's being element [0]; _len is the element count, fixed at creation */
/* NDOF: in-const int32 scalar */
static inline const int32_t *fault_NDOF(const onk_ctx *ctx) { return (const int32_t *)ctx->port[fault_PORT_NDOF]; }
static inline uint32_t fault_NDOF_len(const onk_ctx *ctx) { return ctx->port_len[fault_PORT_NDOF]; }
/* x_in: in-var double [NDOF] */
static inline const double *fault_x_in(const onk_ctx *ctx) { return (const double *)ctx->port[fault_PORT_x_in]; }
static inline uint32_t fault_x_in_len(const onk_ctx *ctx) { return ctx->port_len[fault_PORT_x_in]; }
/* x_out: out-var double [NDOF] */
static inline double *fault_x_out(onk_ctx *ctx) { return (double *)ctx->port[fault_PORT_x_out]; }
static inline uint32_t fault_x_out_len(const onk_ctx *ctx) { return ctx->port_len[fault_PORT_x_out]; }
#ifdef __cplusplus
}
#endif
#endif
