/* stamp_writer.ports.h - written by hand for the runtime's tests, in the form
 * onika generates from tests/parallel/modules/stamp_writer/stamp_writer.module.yaml */
#ifndef STAMP_WRITER_PORTS_H
#define STAMP_WRITER_PORTS_H
#include "onika.h"
#ifdef __cplusplus
extern "C" {
#endif
enum {
    stamp_writer_PORT_stamp = 0, /* out-var double [64] */
    stamp_writer_N_PORTS = 1
};
enum {
    stamp_writer_N_MODS = 0
};
/* the routines are linked as onkm_NAME_*: a module name never takes a library's symbol */
#define stamp_writer_init onkm_stamp_writer_init
#define stamp_writer_on onkm_stamp_writer_on
#define stamp_writer_cycle onkm_stamp_writer_cycle
#define stamp_writer_off onkm_stamp_writer_off
#define stamp_writer_kill onkm_stamp_writer_kill
#define stamp_writer_error onkm_stamp_writer_error
#define stamp_writer_clear onkm_stamp_writer_clear
ONK_MODULE_DECLARE(stamp_writer);
/* the ports, typed: a pointer to the port's elements in the task's local table (to const
 * for an input), a scalar's being element [0]; _len is the element count, fixed at creation */
/* stamp: out-var double [64] */
static inline double *stamp_writer_stamp(onk_ctx *ctx) { return (double *)ctx->port[stamp_writer_PORT_stamp]; }
static inline uint32_t stamp_writer_stamp_len(const onk_ctx *ctx) { return ctx->port_len[stamp_writer_PORT_stamp]; }
#ifdef __cplusplus
}
#endif
#endif
