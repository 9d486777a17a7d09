/*
 * op_client.h - the operator's client of figure 7 (op_client.c).
 */
#ifndef OP_CLIENT_H
#define OP_CLIENT_H

#include "onika.h"

#define OP_MAX_LAT 4096

typedef struct {
    int connected;
    uint32_t n_vars;                /* variables subscribed to               */
    uint64_t samples, dropped;      /* samples received; lost (the server's) */
    uint64_t errors;                /* error replies                          */
    uint64_t n_sets;                /* set replies                            */
    uint64_t lat_ticks[OP_MAX_LAT]; /* applied tick - queued tick             */
    uint64_t lat_wall_ns[OP_MAX_LAT]; /* from the send to the reply           */
} op_client_result;

/* Start the client thread on socket `sock` of program p (it connects as
 * soon as the socket exists); stop it and get what it saw. */
void op_client_start(const onk_program *p, const char *sock);
const op_client_result *op_client_stop(void);

#endif
