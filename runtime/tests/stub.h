/*
 * stub.h - hand-written stand-in for compiler output (like reactor-c's
 * src_gen_stub.c): toy modules (stub_modules.c) and constant program tables
 * (stub_program.c) used by the runtime's unit tests (test_main.c).
 */
#ifndef ONK_STUB_H
#define ONK_STUB_H

#include "onika.h"

#include <pthread.h>

#if ONK_ABI_VERSION != 4
#error "stub tables were written for Onika runtime ABI 4"
#endif

/* ---- toy modules (each provides NAME_init ... NAME_clear) ---- */
/* The stub modules' routines under Onika's names, as a generated NAME.ports.h maps them. */
#define counter_init onkm_counter_init
#define counter_on onkm_counter_on
#define counter_cycle onkm_counter_cycle
#define counter_off onkm_counter_off
#define counter_kill onkm_counter_kill
#define counter_error onkm_counter_error
#define counter_clear onkm_counter_clear
#define follower_init onkm_follower_init
#define follower_on onkm_follower_on
#define follower_cycle onkm_follower_cycle
#define follower_off onkm_follower_off
#define follower_kill onkm_follower_kill
#define follower_error onkm_follower_error
#define follower_clear onkm_follower_clear
#define cproducer_init onkm_cproducer_init
#define cproducer_on onkm_cproducer_on
#define cproducer_cycle onkm_cproducer_cycle
#define cproducer_off onkm_cproducer_off
#define cproducer_kill onkm_cproducer_kill
#define cproducer_error onkm_cproducer_error
#define cproducer_clear onkm_cproducer_clear
#define cconsumer_init onkm_cconsumer_init
#define cconsumer_on onkm_cconsumer_on
#define cconsumer_cycle onkm_cconsumer_cycle
#define cconsumer_off onkm_cconsumer_off
#define cconsumer_kill onkm_cconsumer_kill
#define cconsumer_error onkm_cconsumer_error
#define cconsumer_clear onkm_cconsumer_clear
#define badinit_init onkm_badinit_init
#define badinit_on onkm_badinit_on
#define badinit_cycle onkm_badinit_cycle
#define badinit_off onkm_badinit_off
#define badinit_kill onkm_badinit_kill
#define badinit_error onkm_badinit_error
#define badinit_clear onkm_badinit_clear
#define flaky_init onkm_flaky_init
#define flaky_on onkm_flaky_on
#define flaky_cycle onkm_flaky_cycle
#define flaky_off onkm_flaky_off
#define flaky_kill onkm_flaky_kill
#define flaky_error onkm_flaky_error
#define flaky_clear onkm_flaky_clear
#define guard_init onkm_guard_init
#define guard_on onkm_guard_on
#define guard_cycle onkm_guard_cycle
#define guard_off onkm_guard_off
#define guard_kill onkm_guard_kill
#define guard_error onkm_guard_error
#define guard_clear onkm_guard_clear
#define target_init onkm_target_init
#define target_on onkm_target_on
#define target_cycle onkm_target_cycle
#define target_off onkm_target_off
#define target_kill onkm_target_kill
#define target_error onkm_target_error
#define target_clear onkm_target_clear
#define waiter_init onkm_waiter_init
#define waiter_on onkm_waiter_on
#define waiter_cycle onkm_waiter_cycle
#define waiter_off onkm_waiter_off
#define waiter_kill onkm_waiter_kill
#define waiter_error onkm_waiter_error
#define waiter_clear onkm_waiter_clear
#define sigraiser_init onkm_sigraiser_init
#define sigraiser_on onkm_sigraiser_on
#define sigraiser_cycle onkm_sigraiser_cycle
#define sigraiser_off onkm_sigraiser_off
#define sigraiser_kill onkm_sigraiser_kill
#define sigraiser_error onkm_sigraiser_error
#define sigraiser_clear onkm_sigraiser_clear
#define accum_init onkm_accum_init
#define accum_on onkm_accum_on
#define accum_cycle onkm_accum_cycle
#define accum_off onkm_accum_off
#define accum_kill onkm_accum_kill
#define accum_error onkm_accum_error
#define accum_clear onkm_accum_clear
#define mirror_init onkm_mirror_init
#define mirror_on onkm_mirror_on
#define mirror_cycle onkm_mirror_cycle
#define mirror_off onkm_mirror_off
#define mirror_kill onkm_mirror_kill
#define mirror_error onkm_mirror_error
#define mirror_clear onkm_mirror_clear
#define lagcheck_init onkm_lagcheck_init
#define lagcheck_on onkm_lagcheck_on
#define lagcheck_cycle onkm_lagcheck_cycle
#define lagcheck_off onkm_lagcheck_off
#define lagcheck_kill onkm_lagcheck_kill
#define lagcheck_error onkm_lagcheck_error
#define lagcheck_clear onkm_lagcheck_clear
#define where_init onkm_where_init
#define where_on onkm_where_on
#define where_cycle onkm_where_cycle
#define where_off onkm_where_off
#define where_kill onkm_where_kill
#define where_error onkm_where_error
#define where_clear onkm_where_clear
ONK_MODULE_DECLARE(counter);    /* out-var n (i64) += mod step each cycle     */
ONK_MODULE_DECLARE(follower);   /* in-var src (i64) -> out-var seen (i64)     */
ONK_MODULE_DECLARE(cproducer);  /* out-const ndof (i32), gain (f64) at init   */
ONK_MODULE_DECLARE(cconsumer);  /* in-const ndof, gain; out-var q[ndof]       */
ONK_MODULE_DECLARE(badinit);    /* init allocates then fails                  */
ONK_MODULE_DECLARE(flaky);      /* cycle fails at mod fail_at; error/clear    */
ONK_MODULE_DECLARE(guard);      /* critical: records the reconfiguring flag   */
ONK_MODULE_DECLARE(target);     /* modifier goal[2] (object sink); pos, at_goal */
ONK_MODULE_DECLARE(waiter);     /* aperiodic: records the ticks it ran at     */
ONK_MODULE_DECLARE(sigraiser);  /* raises signal `sig` at tick `at`           */
ONK_MODULE_DECLARE(accum);      /* out-both x: init x = start; cycle x += 1   */
ONK_MODULE_DECLARE(mirror);     /* in-both x -> out-var y; records x at init  */
ONK_MODULE_DECLARE(lagcheck);   /* in-var other: checks lockstep time bounds  */
ONK_MODULE_DECLARE(where);      /* out-var n += 1; records its threads        */
ONK_MODULE_DECLARE(stamp_writer);  /* tests/parallel/modules: stamp[64] = k    */
ONK_MODULE_DECLARE(stamp_checker); /* counts torn stamp vectors               */
ONK_MODULE_DECLARE(fault);         /* modules/fault: fault injection           */
extern const onk_module mod_counter, mod_follower, mod_cproducer, mod_cconsumer, mod_badinit,
    mod_flaky, mod_guard, mod_target, mod_waiter, mod_sigraiser, mod_accum, mod_mirror, mod_lagcheck,
    mod_where, mod_stamp_writer, mod_stamp_checker, mod_fault;

/* ---- what the modules observed (reset by probes_reset) ---- */
#define TRACE_MAX 8192
extern char g_trace[TRACE_MAX];          /* "task.op " for init/on/off/kill/error/clear */
extern const onk_rt *g_rt;               /* set by tests using the step API            */
typedef struct {
    int counter_violations;      /* counter saw its new value in the global table
                                    during its own cycle (copy-out too early)  */
    int counter_checks;          /* cycles where that check could be made      */
    int32_t cons_ndof;           /* cconsumer: ndof in-const seen at init      */
    double cons_gain;            /* cconsumer: gain in-const seen at init      */
    uint32_t cons_qlen;          /* cconsumer: element count of port q         */
    int badinit_kill_with_state; /* badinit.kill called with its state set     */
    int flaky_errors, flaky_clears; /* Error / Clear calls                     */
    int guard_flag_cycles;       /* guard cycles that saw reconfiguring        */
    uint64_t guard_flag_tick;    /* last tick at which it saw the flag         */
    double target_init_goal[2];  /* goal modifier as seen by target.init       */
    double target_on_goal[8][2]; /* goal as seen by each target.on             */
    int target_n_on;
    uint64_t waiter_ticks[32];   /* ticks at which a waiter cycled             */
    int waiter_n;
    int64_t mirror_init_x;       /* mirror: in-both x seen at init             */
    uint32_t cons_wlen;          /* cconsumer: length of modifier w[NDOF]       */
    double cons_wsum;            /* cconsumer: sum of w[0..wlen)                */
    char target_label[64];       /* target: string modifier 'label' at on       */
    int lag_checks[2], lag_bad[2];  /* lagcheck, by subsystem (0, 1+)          */
    pthread_t where_init_thread[2]; /* where: thread of Init, by subsystem     */
    pthread_t where_cycle_thread[2];/* where: thread of the first Cycle        */
    int where_cycles[2];            /* where: Cycle calls                       */
    int where_moved[2];             /* where: Cycles on another thread          */
} probes_t;
extern probes_t g_probe;
void probes_reset(void);

/* ---- programs ---- */
extern const onk_program prog_basic;     /* consts, copy semantics, divisor, events */
extern const onk_program prog_timeout;   /* job that never completes, timeout 0.05 s */
extern const onk_program prog_switch;    /* two jobs: static vs dynamic             */
#define ONK_TEST_MANY_STEPS 10000
extern const onk_program prog_many_switches; /* prog_switch's jobs alternating, 10000 steps */
void many_steps_fill(void);                /* before using prog_many_switches        */
extern const onk_program prog_objects;   /* job with an object, used twice          */
extern const onk_program prog_initfail;  /* a task whose init fails                 */
extern const onk_program prog_errfail;   /* flaky task, policy FAIL                 */
extern const onk_program prog_errclear;  /* flaky task, policy CLEAR                */
extern const onk_program prog_signal;    /* a task raising a signal                 */
extern const onk_program prog_badabi;    /* abi_version mismatch                    */
extern const onk_program prog_badofs;    /* variable outside the table              */
extern const onk_program prog_both;      /* in-both / out-both ports                */
extern const onk_program prog_two;       /* two subsystems, 10 ms and 25 ms ticks   */
extern const onk_program prog_stale;     /* post-condition waits for its writer     */
extern const onk_program prog_stale_nowriter; /* the same without post.writer       */
/* parallel subsystems */
extern const onk_program prog_lockstep;  /* 10 ms and 25 ms subsystems, 2 jobs each,
                                            each checking the other's progress  */
extern const onk_program prog_service;   /* service "world" (2 ms) + "arm" (10 ms) */
extern const onk_program prog_service_watchdog; /* the world's job times out     */
extern const onk_program prog_only_service;    /* invalid: no non-service subsystem */
extern const onk_program prog_xinit;     /* arm reads consts given by a service  */
extern const onk_program prog_sig2;      /* two subsystems, a signal              */
extern const onk_program prog_torn;      /* stamp writer / checker, 20000 ticks   */
extern const onk_program prog_torn_rt;   /* the same, 3000 ticks (real time)      */
/* faults (modules/fault) */
extern const onk_program prog_fault;       /* guard (critical) + fault, policy FAIL  */
extern const onk_program prog_fault_clear; /* the same, policy CLEAR                 */
extern const onk_program prog_lenobj;      /* an object that disagrees with NDOF    */
enum { FV_NDOF = 0, FV_XIN, FV_XOUT, FV_GUARD };
enum { F_GUARD = 0, F_FAULT };
enum { L_A_CNT = 0, L_B_CNT, L_B_LAG, L_A_LAG };
enum { T_STAMP = 0, T_TORN, T_CHECKED };
enum { X_CONS = 0, X_PROD, X_WHERE_A, X_WHERE_P };

/* task indices of prog_basic (index order differs from init order on purpose) */
enum { B_CONS = 0, B_FOL_AFTER, B_PROD, B_CNT, B_FOL_BEFORE, B_SLOW, B_WAITER, B_NTASKS };
enum { BV_NDOF = 0, BV_GAIN, BV_Q, BV_N, BV_SEEN_AFTER, BV_SEEN_BEFORE, BV_SLOW_N, BV_NVARS };
/* prog_switch */
enum { S_CA = 0, S_CB, S_GUARD, S_KEEP, S_STARTER, S_NTASKS };
enum { SV_NA = 0, SV_NB, SV_GUARD_N, SV_KEEP_N, SV_NVARS };
/* prog_objects */
enum { OV_POS = 0, OV_AT_GOAL };
/* prog_errfail / prog_errclear */
enum { E_CNT = 0, E_FLAKY };

#endif
