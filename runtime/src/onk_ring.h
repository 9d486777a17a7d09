/*
 * onk_ring.h - a bounded lock-free ring of fixed-size slots (onk_ring.c).
 */
#ifndef ONK_RING_H
#define ONK_RING_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

typedef struct {
    uint8_t *slots;            /* cap slots of `size` bytes: seq, then data  */
    uint32_t size, cap;        /* cap a power of two                          */
    _Atomic uint64_t head;     /* next slot to fill (producers)              */
    uint64_t tail;             /* next slot to read (the log's thread)       */
} ring;

/* cap slots (a power of two) of data_bytes each; 0, or -1 out of memory. */
int onk_ring_init(ring *r, uint32_t data_bytes, uint32_t cap);
/* Producers (any thread): a slot to fill, or NULL when full; then publish
 * it with the number *pos. */
uint8_t *onk_ring_claim(ring *r, uint64_t *pos);
void onk_ring_publish(ring *r, uint64_t pos);
/* The one consumer: the oldest published slot, or NULL; then pop it. */
const uint8_t *onk_ring_peek(ring *r);
void onk_ring_pop(ring *r);
/* Is a published slot waiting (the consumer, cheaply, on a tick path)? */
static inline int onk_ring_ready(const ring *r)
{
    const _Atomic uint64_t *seq = (const _Atomic uint64_t *)(r->slots + (size_t)(r->tail & (r->cap - 1)) * r->size);
    return atomic_load_explicit(seq, memory_order_acquire) == r->tail + 1;
}

#endif
