/*
 * onk_ring.c - a bounded lock-free ring of fixed-size slots (Vyukov's
 * MPMC queue, used with one consumer), through which the control threads
 * hand rows and notes to the run log's thread (onika.h, RUN LOG: "the
 * control thread copies a row's bytes into a ring").  A producer never
 * waits: a full ring says so.
 */
#include "onk_ring.h"

#include <stdlib.h>

#define SLOT_SEQ(r, i) ((_Atomic uint64_t *)((r)->slots + (size_t)((i) & ((r)->cap - 1)) * (r)->size))
#define SLOT_DATA(r, i) ((r)->slots + (size_t)((i) & ((r)->cap - 1)) * (r)->size + 8)

int onk_ring_init(ring *r, uint32_t data_bytes, uint32_t cap)
{
    r->size = 8 + ((data_bytes + 7u) & ~7u);
    r->cap = cap;
    r->slots = calloc(cap, r->size);
    if (!r->slots) return -1;
    for (uint32_t i = 0; i < cap; i++) atomic_init(SLOT_SEQ(r, i), i);
    atomic_init(&r->head, 0);
    r->tail = 0;
    return 0;
}

/* A slot to fill, or NULL when full; *pos is its number. */
uint8_t *onk_ring_claim(ring *r, uint64_t *pos)
{
    uint64_t p = atomic_load_explicit(&r->head, memory_order_relaxed);
    for (;;) {
        uint64_t seq = atomic_load_explicit(SLOT_SEQ(r, p), memory_order_acquire);
        int64_t d = (int64_t)(seq - p);
        if (d == 0) {
            if (atomic_compare_exchange_weak_explicit(&r->head, &p, p + 1, memory_order_relaxed,
                                                      memory_order_relaxed))
                break;
        } else if (d < 0) {
            return NULL;
        } else {
            p = atomic_load_explicit(&r->head, memory_order_relaxed);
        }
    }
    *pos = p;
    return SLOT_DATA(r, p);
}

void onk_ring_publish(ring *r, uint64_t pos)
{
    atomic_store_explicit(SLOT_SEQ(r, pos), pos + 1, memory_order_release);
}

/* The oldest filled slot, or NULL (one consumer). */
const uint8_t *onk_ring_peek(ring *r)
{
    uint64_t seq = atomic_load_explicit(SLOT_SEQ(r, r->tail), memory_order_acquire);
    return seq == r->tail + 1 ? SLOT_DATA(r, r->tail) : NULL;
}

void onk_ring_pop(ring *r)
{
    atomic_store_explicit(SLOT_SEQ(r, r->tail), r->tail + r->cap, memory_order_release);
    r->tail++;
}

