/*
 * onk_serve_tap.c - what the control threads hand the operator's endpoint
 * (onika.h, OPERATOR: "telemetry is the observer's row"; the observer's
 * `result`): the only part of the endpoint they run.  They never wait,
 * allocate or make a system call here: a row that a subscription or a
 * read wants is copied whole into a slot of a lock-free ring (claimed,
 * filled, published), a result or a transition into another; a full ring
 * drops it and counts the drop.  Several control threads may give rows at
 * once (real time, several subsystems): the next due time is taken with a
 * compare-and-swap, so each due row is taken once.
 */
#include "onk_serve_impl.h"

#include <stdlib.h>
#include <string.h>

/* ~4 MiB of samples at most, 8 to 256 slots */
static uint32_t sample_slots(uint32_t table_size)
{
    uint32_t cap = 256;
    while (cap > 8 && (uint64_t)cap * (table_size + 24u) > (4u << 20)) cap /= 2;
    return cap;
}

int onk_tap_init(onk_tap *t, uint32_t table_size)
{
    memset(t, 0, sizeof *t);
    t->table_size = table_size;
    if (onk_ring_init(&t->samples, (uint32_t)sizeof(onk_sample) + table_size, sample_slots(table_size)) != 0)
        return -1;
    if (onk_ring_init(&t->events, (uint32_t)sizeof(onk_tapev), 256) != 0) {
        free(t->samples.slots);
        t->samples.slots = NULL;
        return -1;
    }
    for (int i = 0; i < 3; i++) {
        t->latest[i] = calloc(1, sizeof(onk_sample) + table_size);
        if (!t->latest[i]) {
            onk_tap_free(t);
            return -1;
        }
    }
    atomic_init(&t->period_ns, 0);
    atomic_init(&t->next_due, 0);
    atomic_init(&t->want_one, 0);
    atomic_init(&t->row_due, UINT64_MAX);
    atomic_init(&t->keep_latest, 0);
    atomic_init(&t->rows_dropped, 0);
    atomic_init(&t->events_dropped, 0);
    t->back = 0;
    atomic_init(&t->middle, 1);
    t->front = 2;
    return 0;
}

void onk_tap_free(onk_tap *t)
{
    free(t->samples.slots);
    free(t->events.slots);
    for (int i = 0; i < 3; i++) free(t->latest[i]);
    memset(t, 0, sizeof *t);
}

static void put_sample(onk_sample *d, const onk_row *row, uint32_t table_size)
{
    d->t_ns = row->t_ns;
    d->cycle = row->cycle;
    memcpy(d->table, row->table, table_size);
}

void onk_tap_keep(onk_tap *t, const onk_row *row)
{
    /* the simulated clock's rows come one at a time: one producer */
    put_sample(t->latest[t->back], row, t->table_size);
    int old = atomic_exchange_explicit(&t->middle, t->back | 4, memory_order_acq_rel);
    t->back = old & 3;
}

void onk_tap_wake(onk_tap *t) { atomic_store(&t->row_due, 0); }

/* When the next row is wanted, from what the tap now holds; then checked
 * again, so that a wake-up of the server's between the two is not lost
 * (it stores 0 after changing what it wants). */
static void set_due(onk_tap *t, uint64_t period, int keep)
{
    uint64_t due = keep || atomic_load(&t->want_one) ? 0 : period ? atomic_load(&t->next_due) : UINT64_MAX;
    atomic_store(&t->row_due, due);
    if (atomic_load(&t->want_one) || atomic_load(&t->period_ns) != period || atomic_load(&t->keep_latest) != keep)
        atomic_store(&t->row_due, 0);
}

void onk_tap_row(onk_tap *t, const onk_row *row)
{
    int keep = atomic_load_explicit(&t->keep_latest, memory_order_relaxed);
    if (keep) onk_tap_keep(t, row);
    uint64_t period = atomic_load_explicit(&t->period_ns, memory_order_relaxed);
    int take = 0;
    if (atomic_load_explicit(&t->want_one, memory_order_relaxed) &&
        atomic_exchange_explicit(&t->want_one, 0, memory_order_relaxed))
        take = 1;
    if (period) {
        uint64_t due = atomic_load_explicit(&t->next_due, memory_order_relaxed);
        while (row->t_ns >= due) {
            uint64_t next = due + period; /* on the grid, unless it fell behind or starts */
            if (!due || next <= row->t_ns) next = row->t_ns + period;
            if (atomic_compare_exchange_weak_explicit(&t->next_due, &due, next, memory_order_relaxed,
                                                      memory_order_relaxed)) {
                take = 1;
                break;
            }
        }
    }
    if (row->t_ns >= atomic_load_explicit(&t->row_due, memory_order_relaxed)) set_due(t, period, keep);
    if (!take) return;
    uint64_t pos;
    uint8_t *slot = onk_ring_claim(&t->samples, &pos);
    if (!slot) {
        atomic_fetch_add_explicit(&t->rows_dropped, 1, memory_order_relaxed);
        return;
    }
    put_sample((onk_sample *)slot, row, t->table_size);
    onk_ring_publish(&t->samples, pos);
}

static onk_tapev *claim_event(onk_tap *t, uint64_t *pos)
{
    onk_tapev *ev = (onk_tapev *)onk_ring_claim(&t->events, pos);
    if (!ev) atomic_fetch_add_explicit(&t->events_dropped, 1, memory_order_relaxed);
    return ev;
}

void onk_tap_result(onk_tap *t, const onk_cmd_result *r)
{
    uint64_t pos;
    onk_tapev *ev = claim_event(t, &pos);
    if (!ev) return;
    ev->kind = ONK_TAP_RESULT;
    ev->r = *r;
    onk_ring_publish(&t->events, pos);
}

void onk_tap_transition(onk_tap *t, uint32_t subsystem, int32_t from, int32_t to)
{
    uint64_t pos;
    onk_tapev *ev = claim_event(t, &pos);
    if (!ev) return;
    ev->kind = ONK_TAP_TRANSITION;
    ev->subsystem = subsystem;
    ev->from = from;
    ev->to = to;
    onk_ring_publish(&t->events, pos);
}

const onk_sample *onk_tap_latest(onk_tap *t)
{
    if (atomic_load_explicit(&t->middle, memory_order_acquire) & 4) {
        int old = atomic_exchange_explicit(&t->middle, t->front, memory_order_acq_rel);
        t->front = old & 3;
        t->have_latest = 1;
    }
    return t->have_latest ? t->latest[t->front] : NULL;
}
