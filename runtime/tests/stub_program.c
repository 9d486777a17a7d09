/*
 * stub_program.c - hand-written constant tables standing in for the
 * compiler's output (the generated code will look much like this).
 */
#include "stub.h"

#define N(a) ((uint32_t)(sizeof(a) / sizeof((a)[0])))
#define MS(x) ((uint64_t)(x) * 1000000u)

/* Shared modifier tables. */
static const double one[] = { 1 };
static const onk_modifier counter_mods[] = {
    { .name = "step", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = one, .min = -100, .max = 100 },
};

/* ===================== prog_basic ===================== */
static const onk_var basic_vars[] = {
    /* 0 */ { .name = "NDOF", .type = ONK_U32, .offset = 0, .capacity = 1, .count = 1, .len_var = -1 },
    /* 1 */ { .name = "gain", .type = ONK_F64, .offset = 8, .capacity = 1, .count = 1, .len_var = -1 },
    /* 2 */ { .name = "q", .type = ONK_F64, .offset = 16, .capacity = 8, .count = 0, .len_var = BV_NDOF },
    /* 3 */ { .name = "n", .type = ONK_I64, .offset = 80, .capacity = 1, .count = 1, .len_var = -1 },
    /* 4 */ { .name = "seen_after", .type = ONK_I64, .offset = 88, .capacity = 1, .count = 1, .len_var = -1 },
    /* 5 */ { .name = "seen_before", .type = ONK_I64, .offset = 96, .capacity = 1, .count = 1, .len_var = -1 },
    /* 6 */ { .name = "slow_n", .type = ONK_I64, .offset = 104, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_port cons_ports[] = { { BV_NDOF, ONK_IN_CONST }, { BV_GAIN, ONK_IN_CONST }, { BV_Q, ONK_OUT_VAR } };
static const onk_port fol_after_ports[] = { { BV_N, ONK_IN_VAR }, { BV_SEEN_AFTER, ONK_OUT_VAR } };
static const onk_port prod_ports[] = { { BV_NDOF, ONK_OUT_CONST }, { BV_GAIN, ONK_OUT_CONST } };
static const onk_port cnt_ports[] = { { BV_N, ONK_OUT_VAR } };
static const onk_port fol_before_ports[] = { { BV_N, ONK_IN_VAR }, { BV_SEEN_BEFORE, ONK_OUT_VAR } };
static const onk_port slow_ports[] = { { BV_SLOW_N, ONK_OUT_VAR } };
static const onk_port waiter_ports[] = { { BV_SLOW_N, ONK_IN_VAR } };
static const double three[] = { 3 }, two_and_half[] = { 2.5 };
static const onk_modifier prod_mods[] = {
    /* max 9 > capacity of q (8) on purpose: the runtime must refuse it */
    { .name = "ndof", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = three, .min = 1, .max = 9 },
    { .name = "gain", .kind = ONK_MOD_REAL, .count = 1, .len_var = -1, .dflt = two_and_half, .min = 0, .max = 100 },
};
static const double w_dflt[8] = { 1, 2, 3, 4, 5, 6, 7, 8 };
static const onk_modifier cons_mods[] = {
    /* w[NDOF]: symbolic length, capacity 8 */
    { .name = "w", .kind = ONK_MOD_REAL, .count = 8, .len_var = BV_NDOF, .dflt = w_dflt, .min = -100, .max = 100 },
};
static const onk_task basic_tasks[] = {
    [B_CONS] = { .name = "cons", .module = &mod_cconsumer, .ports = cons_ports, .n_ports = N(cons_ports),
                 .modifiers = cons_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    [B_FOL_AFTER] = { .name = "fol_after", .module = &mod_follower, .ports = fol_after_ports,
                      .n_ports = N(fol_after_ports), .divisor = 1, .event_var = -1 },
    [B_PROD] = { .name = "prod", .module = &mod_cproducer, .ports = prod_ports, .n_ports = N(prod_ports),
                 .modifiers = prod_mods, .n_modifiers = N(prod_mods), .divisor = 1, .event_var = -1 },
    [B_CNT] = { .name = "cnt", .module = &mod_counter, .ports = cnt_ports, .n_ports = N(cnt_ports),
                .modifiers = counter_mods, .n_modifiers = N(counter_mods), .divisor = 1, .event_var = -1 },
    [B_FOL_BEFORE] = { .name = "fol_before", .module = &mod_follower, .ports = fol_before_ports,
                       .n_ports = N(fol_before_ports), .divisor = 1, .event_var = -1 },
    [B_SLOW] = { .name = "slow", .module = &mod_counter, .ports = slow_ports, .n_ports = N(slow_ports),
                 .modifiers = counter_mods, .n_modifiers = N(counter_mods), .divisor = 3, .event_var = -1 },
    [B_WAITER] = { .name = "waiter", .module = &mod_waiter, .ports = waiter_ports, .n_ports = N(waiter_ports),
                   .divisor = 0, .event = ONK_EV_VAR_CHANGE, .event_var = BV_SLOW_N },
};
/* prod before cons (const NDOF, gain); fol_before before cnt, fol_after after it. */
static const uint32_t basic_init_order[] = { B_PROD, B_CONS, B_FOL_BEFORE, B_CNT, B_FOL_AFTER, B_SLOW, B_WAITER };
static const uint32_t basic_run_tasks[] = { B_CONS, B_FOL_AFTER, B_PROD, B_CNT, B_FOL_BEFORE, B_SLOW, B_WAITER };
static const onk_job basic_jobs[] = {
    { .name = "run", .tasks = basic_run_tasks, .n_tasks = N(basic_run_tasks),
      .post = { .writer = -1, .var = BV_N, .op = ONK_OP_GE, .value = 10 } },
};
static const onk_step basic_steps[] = { { 0, -1 } };
static const onk_subsystem basic_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = basic_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
const onk_program prog_basic = {
    .abi_version = ONK_ABI_VERSION, .name = "basic",
    .vars = basic_vars, .n_vars = N(basic_vars), .table_size = 112,
    .tasks = basic_tasks, .n_tasks = N(basic_tasks), .init_order = basic_init_order,
    .subsystems = basic_ss, .n_subsystems = 1,
};

/* ===================== prog_timeout (same variables and tasks) ===================== */
static const uint32_t timeout_tasks[] = { B_PROD, B_CNT };
static const onk_job timeout_jobs[] = {
    { .name = "wait", .tasks = timeout_tasks, .n_tasks = N(timeout_tasks),
      .post = { .writer = -1, .var = BV_N, .op = ONK_OP_GE, .value = 1000 }, .timeout_s = 0.05 },
};
static const onk_subsystem timeout_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = timeout_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
const onk_program prog_timeout = {
    .abi_version = ONK_ABI_VERSION, .name = "timeout",
    .vars = basic_vars, .n_vars = N(basic_vars), .table_size = 112,
    .tasks = basic_tasks, .n_tasks = N(basic_tasks), .init_order = basic_init_order,
    .subsystems = timeout_ss, .n_subsystems = 1,
};

/* ===================== prog_switch ===================== */
static const onk_var switch_vars[] = {
    [SV_NA] = { .name = "na", .type = ONK_I64, .offset = 0, .capacity = 1, .count = 1, .len_var = -1 },
    [SV_NB] = { .name = "nb", .type = ONK_I64, .offset = 8, .capacity = 1, .count = 1, .len_var = -1 },
    [SV_GUARD_N] = { .name = "guard_n", .type = ONK_I64, .offset = 16, .capacity = 1, .count = 1, .len_var = -1 },
    [SV_KEEP_N] = { .name = "keep_n", .type = ONK_I64, .offset = 24, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_port ca_ports[] = { { SV_NA, ONK_OUT_VAR } };
static const onk_port cb_ports[] = { { SV_NB, ONK_OUT_VAR } };
static const onk_port guard_ports[] = { { SV_GUARD_N, ONK_OUT_VAR } };
static const onk_port keep_ports[] = { { SV_KEEP_N, ONK_OUT_VAR } };
static const onk_task switch_tasks[] = {
    [S_CA] = { .name = "ca", .module = &mod_counter, .ports = ca_ports, .n_ports = 1,
               .modifiers = counter_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    [S_CB] = { .name = "cb", .module = &mod_counter, .ports = cb_ports, .n_ports = 1,
               .modifiers = counter_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    [S_GUARD] = { .name = "guard", .module = &mod_guard, .ports = guard_ports, .n_ports = 1,
                  .divisor = 1, .event_var = -1, .critical = 1 },
    [S_KEEP] = { .name = "keep", .module = &mod_counter, .ports = keep_ports, .n_ports = 1,
                 .modifiers = counter_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    [S_STARTER] = { .name = "starter", .module = &mod_waiter, .divisor = 0, .event = ONK_EV_JOB_START,
                    .event_var = -1 },
};
static const uint32_t switch_init_order[] = { S_GUARD, S_KEEP, S_CA, S_CB, S_STARTER };
static const uint32_t job_a_tasks[] = { S_CA, S_GUARD, S_KEEP, S_STARTER };
static const uint32_t job_b_tasks[] = { S_CB, S_GUARD, S_KEEP, S_STARTER };
static const onk_job switch_jobs[] = {
    { .name = "job_a", .tasks = job_a_tasks, .n_tasks = N(job_a_tasks),
      .post = { .writer = -1, .var = SV_NA, .op = ONK_OP_GE, .value = 5 } },
    { .name = "job_b", .tasks = job_b_tasks, .n_tasks = N(job_b_tasks),
      .post = { .writer = -1, .var = SV_NB, .op = ONK_OP_GE, .value = 5 } },
};
static const onk_step switch_steps[] = { { 0, -1 }, { 1, -1 } };
static const onk_subsystem switch_ss[] = {
    { .name = "cell", .tick_ns = MS(1), .jobs = switch_jobs, .n_jobs = 2, .steps = switch_steps, .n_steps = 2 },
};
const onk_program prog_switch = {
    .abi_version = ONK_ABI_VERSION, .name = "switch",
    .vars = switch_vars, .n_vars = N(switch_vars), .table_size = 32,
    .tasks = switch_tasks, .n_tasks = N(switch_tasks), .init_order = switch_init_order,
    .subsystems = switch_ss, .n_subsystems = 1, .default_mode = ONK_MODE_STATIC,
};

/* ===================== prog_many_switches ===================== */
/* prog_switch's two jobs, alternating for ONK_TEST_MANY_STEPS steps (more
 * transitions than a subsystem's ring holds: filled by many_steps_fill). */
onk_step many_steps[ONK_TEST_MANY_STEPS];
static const onk_subsystem many_ss[] = {
    { .name = "cell", .tick_ns = MS(1), .jobs = switch_jobs, .n_jobs = 2, .steps = many_steps,
      .n_steps = ONK_TEST_MANY_STEPS },
};
const onk_program prog_many_switches = {
    .abi_version = ONK_ABI_VERSION, .name = "many",
    .vars = switch_vars, .n_vars = N(switch_vars), .table_size = 32,
    .tasks = switch_tasks, .n_tasks = N(switch_tasks), .init_order = switch_init_order,
    .subsystems = many_ss, .n_subsystems = 1, .default_mode = ONK_MODE_DYNAMIC,
};
void many_steps_fill(void)
{
    for (uint32_t i = 0; i < ONK_TEST_MANY_STEPS; i++)
        many_steps[i] = (onk_step){ i % 2, -1 };
}

/* ===================== prog_objects ===================== */
static const onk_var objects_vars[] = {
    [OV_POS] = { .name = "pos", .type = ONK_F64, .offset = 0, .capacity = 2, .count = 2, .len_var = -1 },
    [OV_AT_GOAL] = { .name = "at_goal", .type = ONK_BOOL, .offset = 16, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_port tgt_ports[] = { { OV_POS, ONK_OUT_VAR }, { OV_AT_GOAL, ONK_OUT_VAR } };
static const double zero2[] = { 0, 0 };
static const onk_modifier tgt_mods[] = {
    { .name = "goal", .kind = ONK_MOD_REAL, .count = 2, .len_var = -1, .dflt = zero2, .min = -100, .max = 100 },
    { .name = "label", .kind = ONK_MOD_STRING, .count = 1, .len_var = -1, .str_dflt = "home" },
};
static const onk_task objects_tasks[] = {
    { .name = "tgt", .module = &mod_target, .ports = tgt_ports, .n_ports = 2, .modifiers = tgt_mods,
      .n_modifiers = N(tgt_mods), .divisor = 1, .event_var = -1 },
};
static const uint32_t objects_init_order[] = { 0 };
static const double obj_a[] = { 1, 2 }, obj_b[] = { 3, 4 };
static const onk_object objects_objs[] = { { "A", obj_a, 2 }, { "B", obj_b, 2 } };
static const uint32_t goto_tasks[] = { 0 };
static const onk_sink goto_sinks[] = { { .task = 0, .modifier = 0 } };
static const onk_job objects_jobs[] = {
    { .name = "goto", .tasks = goto_tasks, .n_tasks = 1, .post = { .writer = -1, .var = OV_AT_GOAL, .op = ONK_OP_TRUE },
      .sinks = goto_sinks, .n_sinks = 1 },
};
static const onk_step objects_steps[] = { { 0, 0 }, { 0, 1 } }; /* goto A, goto B */
static const onk_subsystem objects_ss[] = {
    { .name = "nav", .tick_ns = MS(10), .jobs = objects_jobs, .n_jobs = 1, .steps = objects_steps, .n_steps = 2 },
};
const onk_program prog_objects = {
    .abi_version = ONK_ABI_VERSION, .name = "objects",
    .vars = objects_vars, .n_vars = N(objects_vars), .table_size = 24,
    .tasks = objects_tasks, .n_tasks = 1, .init_order = objects_init_order,
    .subsystems = objects_ss, .n_subsystems = 1, .objects = objects_objs, .n_objects = 2,
};

/* ===================== prog_initfail ===================== */
static const onk_var two_vars[] = {
    { .name = "n", .type = ONK_I64, .offset = 0, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "m", .type = ONK_I64, .offset = 8, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_port n_out[] = { { 0, ONK_OUT_VAR } };
static const onk_port m_out[] = { { 1, ONK_OUT_VAR } };
static const onk_task initfail_tasks[] = {
    { .name = "c1", .module = &mod_counter, .ports = n_out, .n_ports = 1, .modifiers = counter_mods,
      .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    { .name = "bad", .module = &mod_badinit, .divisor = 1, .event_var = -1 },
    { .name = "c2", .module = &mod_counter, .ports = m_out, .n_ports = 1, .modifiers = counter_mods,
      .n_modifiers = 1, .divisor = 1, .event_var = -1 },
};
static const uint32_t order012[] = { 0, 1, 2 };
static const uint32_t tasks012[] = { 0, 1, 2 };
static const onk_job initfail_jobs[] = {
    { .name = "run", .tasks = tasks012, .n_tasks = 3, .post = { .writer = -1, .var = 0, .op = ONK_OP_GE, .value = 3 } },
};
static const onk_subsystem initfail_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = initfail_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
const onk_program prog_initfail = {
    .abi_version = ONK_ABI_VERSION, .name = "initfail",
    .vars = two_vars, .n_vars = 2, .table_size = 16,
    .tasks = initfail_tasks, .n_tasks = 3, .init_order = order012,
    .subsystems = initfail_ss, .n_subsystems = 1,
};
const onk_program prog_badabi = {
    .abi_version = 99, .name = "badabi",
    .vars = two_vars, .n_vars = 2, .table_size = 16,
    .tasks = initfail_tasks, .n_tasks = 3, .init_order = order012,
    .subsystems = initfail_ss, .n_subsystems = 1,
};
const onk_program prog_badofs = {
    .abi_version = ONK_ABI_VERSION, .name = "badofs",
    .vars = two_vars, .n_vars = 2, .table_size = 12, /* m at 8..16 does not fit */
    .tasks = initfail_tasks, .n_tasks = 3, .init_order = order012,
    .subsystems = initfail_ss, .n_subsystems = 1,
};

/* ===================== prog_errfail / prog_errclear ===================== */
static const double minus_one[] = { -1 }, zero1[] = { 0 };
static const onk_modifier flaky_mods[] = {
    { .name = "fail_at", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = minus_one, .min = -1, .max = 1e6 },
    { .name = "recover", .kind = ONK_MOD_BOOL, .count = 1, .len_var = -1, .dflt = zero1, .min = 0, .max = 1 },
    { .name = "clear_after", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = zero1, .min = 0, .max = 100 },
    { .name = "fail_on", .kind = ONK_MOD_BOOL, .count = 1, .len_var = -1, .dflt = zero1, .min = 0, .max = 1 },
};
static const onk_task err_tasks[] = {
    [E_CNT] = { .name = "cnt", .module = &mod_counter, .ports = n_out, .n_ports = 1, .modifiers = counter_mods,
                .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    [E_FLAKY] = { .name = "fl", .module = &mod_flaky, .ports = m_out, .n_ports = 1, .modifiers = flaky_mods,
                  .n_modifiers = N(flaky_mods), .divisor = 1, .event_var = -1 },
};
static const uint32_t order01[] = { 0, 1 };
static const onk_job errfail_jobs[] = {
    { .name = "work", .tasks = order01, .n_tasks = 2, .post = { .writer = -1, .var = 0, .op = ONK_OP_GE, .value = 10 },
      .on_error = ONK_ON_ERROR_FAIL },
};
static const onk_job errclear_jobs[] = {
    { .name = "work", .tasks = order01, .n_tasks = 2, .post = { .writer = -1, .var = 0, .op = ONK_OP_GE, .value = 10 },
      .on_error = ONK_ON_ERROR_CLEAR },
};
static const onk_subsystem errfail_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = errfail_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
static const onk_subsystem errclear_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = errclear_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
const onk_program prog_errfail = {
    .abi_version = ONK_ABI_VERSION, .name = "errfail",
    .vars = two_vars, .n_vars = 2, .table_size = 16,
    .tasks = err_tasks, .n_tasks = 2, .init_order = order01,
    .subsystems = errfail_ss, .n_subsystems = 1,
};
const onk_program prog_errclear = {
    .abi_version = ONK_ABI_VERSION, .name = "errclear",
    .vars = two_vars, .n_vars = 2, .table_size = 16,
    .tasks = err_tasks, .n_tasks = 2, .init_order = order01,
    .subsystems = errclear_ss, .n_subsystems = 1,
};

/* ===================== prog_signal ===================== */
static const double at3[] = { 3 }, sigint[] = { 2 };
static const onk_modifier sig_mods[] = {
    { .name = "at", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = at3, .min = 0, .max = 1e6 },
    { .name = "sig", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = sigint, .min = 1, .max = 64 },
};
static const onk_task signal_tasks[] = {
    { .name = "cnt", .module = &mod_counter, .ports = n_out, .n_ports = 1, .modifiers = counter_mods,
      .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    { .name = "sig", .module = &mod_sigraiser, .modifiers = sig_mods, .n_modifiers = 2, .divisor = 1,
      .event_var = -1 },
};
static const onk_job signal_jobs[] = {
    { .name = "run", .tasks = order01, .n_tasks = 2, .post = { .writer = -1, .var = 0, .op = ONK_OP_GE, .value = 1e9 } },
};
static const onk_subsystem signal_ss[] = {
    { .name = "arm", .tick_ns = MS(1), .jobs = signal_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
const onk_program prog_signal = {
    .abi_version = ONK_ABI_VERSION, .name = "signal",
    .vars = two_vars, .n_vars = 2, .table_size = 16,
    .tasks = signal_tasks, .n_tasks = 2, .init_order = order01,
    .subsystems = signal_ss, .n_subsystems = 1,
};

/* ===================== prog_both ===================== */
static const onk_var both_vars[] = {
    { .name = "x", .type = ONK_I64, .offset = 0, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "y", .type = ONK_I64, .offset = 8, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_port accum_ports[] = { { 0, ONK_OUT_BOTH } };
static const onk_port mirror_ports[] = { { 0, ONK_IN_BOTH }, { 1, ONK_OUT_VAR } };
static const double hundred[] = { 100 };
static const onk_modifier accum_mods[] = {
    { .name = "start", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = hundred, .min = 0, .max = 1000 },
};
static const onk_task both_tasks[] = {
    { .name = "src", .module = &mod_accum, .ports = accum_ports, .n_ports = 1, .modifiers = accum_mods,
      .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    { .name = "dst", .module = &mod_mirror, .ports = mirror_ports, .n_ports = 2, .divisor = 1, .event_var = -1 },
};
static const onk_job both_jobs[] = {
    { .name = "run", .tasks = order01, .n_tasks = 2, .post = { .writer = -1, .var = 1, .op = ONK_OP_GE, .value = 103 } },
};
static const onk_subsystem both_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = both_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
const onk_program prog_both = {
    .abi_version = ONK_ABI_VERSION, .name = "both",
    .vars = both_vars, .n_vars = 2, .table_size = 16,
    .tasks = both_tasks, .n_tasks = 2, .init_order = order01,
    .subsystems = both_ss, .n_subsystems = 1,
};

/* ===================== prog_two: two subsystems ===================== */
static const onk_task two_tasks[] = {
    { .name = "arm_cnt", .module = &mod_counter, .subsystem = 0, .ports = n_out, .n_ports = 1,
      .modifiers = counter_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    { .name = "grip_cnt", .module = &mod_counter, .subsystem = 1, .ports = m_out, .n_ports = 1,
      .modifiers = counter_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
};
static const uint32_t only0[] = { 0 }, only1[] = { 1 };
static const onk_job arm_jobs[] = {
    { .name = "reach", .tasks = only0, .n_tasks = 1, .post = { .writer = -1, .var = 0, .op = ONK_OP_GE, .value = 5 } },
};
static const onk_job grip_jobs[] = {
    { .name = "close", .tasks = only1, .n_tasks = 1, .post = { .writer = -1, .var = 1, .op = ONK_OP_EQ, .value = 3 } },
};
static const onk_subsystem two_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = arm_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
    { .name = "grip", .tick_ns = MS(25), .jobs = grip_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
const onk_program prog_two = {
    .abi_version = ONK_ABI_VERSION, .name = "two",
    .vars = two_vars, .n_vars = 2, .table_size = 16,
    .tasks = two_tasks, .n_tasks = 2, .init_order = order01,
    .subsystems = two_ss, .n_subsystems = 2,
};

/* ===================== prog_stale / prog_stale_nowriter =====================
 * One slow counter (every 3 ticks) writes n.  Job "a" runs until n >= 2 (tick
 * 3); job "b" until n >= 1, which the value left by job "a" already meets.
 * With post.writer set, "b" waits for the counter's first cycle in "b" (tick
 * 6); without it, "b" ends on its first tick (tick 4). */
static const onk_var stale_vars[] = {
    { .name = "n", .type = ONK_I64, .offset = 0, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_task stale_tasks[] = {
    { .name = "slow", .module = &mod_counter, .ports = n_out, .n_ports = 1, .modifiers = counter_mods,
      .n_modifiers = 1, .divisor = 3, .event_var = -1 },
};
static const uint32_t stale_order[] = { 0 };
static const onk_job stale_jobs[] = {
    { .name = "a", .tasks = stale_order, .n_tasks = 1, .post = { .writer = 0, .var = 0, .op = ONK_OP_GE, .value = 2 } },
    { .name = "b", .tasks = stale_order, .n_tasks = 1, .post = { .writer = 0, .var = 0, .op = ONK_OP_GE, .value = 1 } },
};
static const onk_job stale_jobs_nowriter[] = {
    { .name = "a", .tasks = stale_order, .n_tasks = 1, .post = { .writer = -1, .var = 0, .op = ONK_OP_GE, .value = 2 } },
    { .name = "b", .tasks = stale_order, .n_tasks = 1, .post = { .writer = -1, .var = 0, .op = ONK_OP_GE, .value = 1 } },
};
static const onk_step stale_steps[] = { { 0, -1 }, { 1, -1 } };
static const onk_subsystem stale_ss[] = {
    { .name = "s", .tick_ns = MS(10), .jobs = stale_jobs, .n_jobs = 2, .steps = stale_steps, .n_steps = 2 },
};
static const onk_subsystem stale_ss_nowriter[] = {
    { .name = "s", .tick_ns = MS(10), .jobs = stale_jobs_nowriter, .n_jobs = 2, .steps = stale_steps, .n_steps = 2 },
};
const onk_program prog_stale = {
    .abi_version = ONK_ABI_VERSION, .name = "stale", .vars = stale_vars, .n_vars = 1, .table_size = 8,
    .tasks = stale_tasks, .n_tasks = 1, .init_order = stale_order, .subsystems = stale_ss, .n_subsystems = 1,
    .default_mode = ONK_MODE_DYNAMIC,
};
const onk_program prog_stale_nowriter = {
    .abi_version = ONK_ABI_VERSION, .name = "stale", .vars = stale_vars, .n_vars = 1, .table_size = 8,
    .tasks = stale_tasks, .n_tasks = 1, .init_order = stale_order, .subsystems = stale_ss_nowriter,
    .n_subsystems = 1, .default_mode = ONK_MODE_DYNAMIC,
};

/* ===================== parallel subsystems ===================== */

/* ---- prog_lockstep: "a" (10 ms) and "b" (25 ms), two jobs each ----
 * a: reach until a_n >= 5 (tick 4, 40 ms), lift until a_n >= 12 (tick 11, 110 ms).
 * b: close until b_n >= 3 (tick 2, 50 ms), open until b_n >= 8 (tick 7, 175 ms).
 * Each subsystem has a lagcheck task reading the other's counter. */
static const onk_var lock_vars[] = {
    { .name = "a_n", .type = ONK_I64, .offset = 0, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "b_n", .type = ONK_I64, .offset = 8, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_port a_n_out[] = { { 0, ONK_OUT_VAR } }, b_n_out[] = { { 1, ONK_OUT_VAR } };
static const onk_port a_n_in[] = { { 0, ONK_IN_VAR } }, b_n_in[] = { { 1, ONK_IN_VAR } };
static const double ms10[] = { 10 }, ms25[] = { 25 }, total12[] = { 12 }, total8[] = { 8 };
static const onk_modifier b_lag_mods[] = {
    { .name = "own_ms", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = ms25, .min = 1, .max = 1000 },
    { .name = "other_ms", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = ms10, .min = 1, .max = 1000 },
    { .name = "other_total", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = total12, .min = 0, .max = 1e6 },
};
static const onk_modifier a_lag_mods[] = {
    { .name = "own_ms", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = ms10, .min = 1, .max = 1000 },
    { .name = "other_ms", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = ms25, .min = 1, .max = 1000 },
    { .name = "other_total", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = total8, .min = 0, .max = 1e6 },
};
static const onk_task lock_tasks[] = {
    [L_A_CNT] = { .name = "a_cnt", .module = &mod_counter, .subsystem = 0, .ports = a_n_out, .n_ports = 1,
                  .modifiers = counter_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    [L_B_CNT] = { .name = "b_cnt", .module = &mod_counter, .subsystem = 1, .ports = b_n_out, .n_ports = 1,
                  .modifiers = counter_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    [L_B_LAG] = { .name = "b_lag", .module = &mod_lagcheck, .subsystem = 1, .ports = a_n_in, .n_ports = 1,
                  .modifiers = b_lag_mods, .n_modifiers = 3, .divisor = 1, .event_var = -1 },
    [L_A_LAG] = { .name = "a_lag", .module = &mod_lagcheck, .subsystem = 0, .ports = b_n_in, .n_ports = 1,
                  .modifiers = a_lag_mods, .n_modifiers = 3, .divisor = 1, .event_var = -1 },
};
static const uint32_t lock_order[] = { L_A_CNT, L_B_CNT, L_A_LAG, L_B_LAG };
static const uint32_t lock_a_tasks[] = { L_A_CNT, L_A_LAG }, lock_b_tasks[] = { L_B_CNT, L_B_LAG };
static const onk_job lock_a_jobs[] = {
    { .name = "reach", .tasks = lock_a_tasks, .n_tasks = 2, .post = { .writer = L_A_CNT, .var = 0, .op = ONK_OP_GE, .value = 5 } },
    { .name = "lift", .tasks = lock_a_tasks, .n_tasks = 2, .post = { .writer = L_A_CNT, .var = 0, .op = ONK_OP_GE, .value = 12 } },
};
static const onk_job lock_b_jobs[] = {
    { .name = "close", .tasks = lock_b_tasks, .n_tasks = 2, .post = { .writer = L_B_CNT, .var = 1, .op = ONK_OP_GE, .value = 3 } },
    { .name = "open", .tasks = lock_b_tasks, .n_tasks = 2, .post = { .writer = L_B_CNT, .var = 1, .op = ONK_OP_GE, .value = 8 } },
};
static const onk_step two_steps[] = { { 0, -1 }, { 1, -1 } };
static const onk_subsystem lock_ss[] = {
    { .name = "a", .tick_ns = MS(10), .jobs = lock_a_jobs, .n_jobs = 2, .steps = two_steps, .n_steps = 2 },
    { .name = "b", .tick_ns = MS(25), .jobs = lock_b_jobs, .n_jobs = 2, .steps = two_steps, .n_steps = 2 },
};
const onk_program prog_lockstep = {
    .abi_version = ONK_ABI_VERSION, .name = "lockstep", .vars = lock_vars, .n_vars = 2, .table_size = 16,
    .tasks = lock_tasks, .n_tasks = N(lock_tasks), .init_order = lock_order, .subsystems = lock_ss,
    .n_subsystems = 2, .default_mode = ONK_MODE_DYNAMIC,
};

/* ---- prog_service: service "world" (2 ms, never-ending job) + "arm" (10 ms) ---- */
static const onk_var svc_vars[] = {
    { .name = "w_n", .type = ONK_I64, .offset = 0, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "a_n", .type = ONK_I64, .offset = 8, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_task svc_tasks[] = {
    { .name = "w_cnt", .module = &mod_counter, .subsystem = 0, .ports = a_n_out /* var 0 */, .n_ports = 1,
      .modifiers = counter_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    { .name = "a_cnt", .module = &mod_counter, .subsystem = 1, .ports = b_n_out /* var 1 */, .n_ports = 1,
      .modifiers = counter_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
};
static const onk_job svc_world_jobs[] = {
    { .name = "run", .tasks = only0, .n_tasks = 1, .post = { .writer = -1, .var = -1 } },
};
static const onk_job svc_world_watchdog_jobs[] = {
    { .name = "run", .tasks = only0, .n_tasks = 1, .post = { .writer = -1, .var = -1 }, .timeout_s = 0.02 },
};
static const onk_job svc_arm_jobs[] = {
    { .name = "reach", .tasks = only1, .n_tasks = 1, .post = { .writer = 1, .var = 1, .op = ONK_OP_GE, .value = 5 } },
};
static const onk_subsystem svc_ss[] = {
    { .name = "world", .tick_ns = MS(2), .jobs = svc_world_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1,
      .service = 1 },
    { .name = "arm", .tick_ns = MS(10), .jobs = svc_arm_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
static const onk_subsystem svc_watchdog_ss[] = {
    { .name = "world", .tick_ns = MS(2), .jobs = svc_world_watchdog_jobs, .n_jobs = 1, .steps = basic_steps,
      .n_steps = 1, .service = 1 },
    { .name = "arm", .tick_ns = MS(10), .jobs = svc_arm_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
static const onk_subsystem svc_only_ss[] = {
    { .name = "world", .tick_ns = MS(2), .jobs = svc_world_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1,
      .service = 1 },
    { .name = "arm", .tick_ns = MS(10), .jobs = svc_arm_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1,
      .service = 1 },
};
const onk_program prog_service = {
    .abi_version = ONK_ABI_VERSION, .name = "service", .vars = svc_vars, .n_vars = 2, .table_size = 16,
    .tasks = svc_tasks, .n_tasks = 2, .init_order = order01, .subsystems = svc_ss, .n_subsystems = 2,
};
const onk_program prog_service_watchdog = {
    .abi_version = ONK_ABI_VERSION, .name = "watchdog", .vars = svc_vars, .n_vars = 2, .table_size = 16,
    .tasks = svc_tasks, .n_tasks = 2, .init_order = order01, .subsystems = svc_watchdog_ss, .n_subsystems = 2,
};
const onk_program prog_only_service = {
    .abi_version = ONK_ABI_VERSION, .name = "services", .vars = svc_vars, .n_vars = 2, .table_size = 16,
    .tasks = svc_tasks, .n_tasks = 2, .init_order = order01, .subsystems = svc_only_ss, .n_subsystems = 2,
};

/* ---- prog_xinit: subsystem "arm" (0) reads consts given by a task of the
 * service subsystem "plant" (1); the global init order puts the producer
 * first although its subsystem comes second. ---- */
static const onk_var xinit_vars[] = {
    { .name = "NDOF", .type = ONK_U32, .offset = 0, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "gain", .type = ONK_F64, .offset = 8, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "q", .type = ONK_F64, .offset = 16, .capacity = 8, .count = 0, .len_var = 0 },
    { .name = "arm_n", .type = ONK_I64, .offset = 80, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "plant_n", .type = ONK_I64, .offset = 88, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_port xcons_ports[] = { { 0, ONK_IN_CONST }, { 1, ONK_IN_CONST }, { 2, ONK_OUT_VAR } };
static const onk_port xprod_ports[] = { { 0, ONK_OUT_CONST }, { 1, ONK_OUT_CONST } };
static const onk_port arm_n_out[] = { { 3, ONK_OUT_VAR } }, plant_n_out[] = { { 4, ONK_OUT_VAR } };
static const onk_task xinit_tasks[] = {
    [X_CONS] = { .name = "cons", .module = &mod_cconsumer, .subsystem = 0, .ports = xcons_ports, .n_ports = 3,
                 .modifiers = cons_mods, .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    [X_PROD] = { .name = "prod", .module = &mod_cproducer, .subsystem = 1, .ports = xprod_ports, .n_ports = 2,
                 .modifiers = prod_mods, .n_modifiers = N(prod_mods), .divisor = 1, .event_var = -1 },
    [X_WHERE_A] = { .name = "where_a", .module = &mod_where, .subsystem = 0, .ports = arm_n_out, .n_ports = 1,
                    .divisor = 1, .event_var = -1 },
    [X_WHERE_P] = { .name = "where_p", .module = &mod_where, .subsystem = 1, .ports = plant_n_out, .n_ports = 1,
                    .divisor = 1, .event_var = -1 },
};
static const uint32_t xinit_order[] = { X_PROD, X_CONS, X_WHERE_A, X_WHERE_P };
static const uint32_t xinit_arm_tasks[] = { X_CONS, X_WHERE_A }, xinit_plant_tasks[] = { X_PROD, X_WHERE_P };
static const onk_job xinit_arm_jobs[] = {
    { .name = "run", .tasks = xinit_arm_tasks, .n_tasks = 2, .post = { .writer = X_WHERE_A, .var = 3, .op = ONK_OP_GE, .value = 20 } },
};
static const onk_job xinit_plant_jobs[] = {
    { .name = "serve", .tasks = xinit_plant_tasks, .n_tasks = 2, .post = { .writer = -1, .var = -1 } },
};
static const onk_subsystem xinit_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = xinit_arm_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
    { .name = "plant", .tick_ns = MS(5), .jobs = xinit_plant_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1,
      .service = 1 },
};
const onk_program prog_xinit = {
    .abi_version = ONK_ABI_VERSION, .name = "xinit", .vars = xinit_vars, .n_vars = N(xinit_vars), .table_size = 96,
    .tasks = xinit_tasks, .n_tasks = N(xinit_tasks), .init_order = xinit_order, .subsystems = xinit_ss,
    .n_subsystems = 2, .default_mode = ONK_MODE_STATIC,
};

static const uint32_t only2[] = { 2 };

/* ---- prog_sig2: "arm" (1 ms: counter, signal raiser) and "grip" (2 ms: counter) ---- */
static const onk_task sig2_tasks[] = {
    { .name = "cnt", .module = &mod_counter, .subsystem = 0, .ports = n_out, .n_ports = 1, .modifiers = counter_mods,
      .n_modifiers = 1, .divisor = 1, .event_var = -1 },
    { .name = "sig", .module = &mod_sigraiser, .subsystem = 0, .modifiers = sig_mods, .n_modifiers = 2, .divisor = 1,
      .event_var = -1 },
    { .name = "cnt2", .module = &mod_counter, .subsystem = 1, .ports = m_out, .n_ports = 1, .modifiers = counter_mods,
      .n_modifiers = 1, .divisor = 1, .event_var = -1 },
};
static const onk_job sig2_grip_jobs[] = {
    { .name = "grip", .tasks = only2, .n_tasks = 1, .post = { .writer = -1, .var = 1, .op = ONK_OP_GE, .value = 1e9 } },
};
static const onk_subsystem sig2_ss[] = {
    { .name = "arm", .tick_ns = MS(1), .jobs = signal_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
    { .name = "grip", .tick_ns = MS(2), .jobs = sig2_grip_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
const onk_program prog_sig2 = {
    .abi_version = ONK_ABI_VERSION, .name = "sig2", .vars = two_vars, .n_vars = 2, .table_size = 16,
    .tasks = sig2_tasks, .n_tasks = 3, .init_order = order012, .subsystems = sig2_ss, .n_subsystems = 2,
};

/* ---- prog_torn / prog_torn_rt: stamp_writer (service "writer") and
 * stamp_checker ("checker"), both every 100 us, so that every instant has
 * a copy-out of stamp[64] and a copy-in of it on two threads at once. ---- */
static const onk_var torn_vars[] = {
    [T_STAMP] = { .name = "stamp", .type = ONK_F64, .offset = 0, .capacity = 64, .count = 64, .len_var = -1 },
    [T_TORN] = { .name = "torn", .type = ONK_I32, .offset = 512, .capacity = 1, .count = 1, .len_var = -1 },
    [T_CHECKED] = { .name = "checked", .type = ONK_I32, .offset = 516, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_port writer_ports[] = { { T_STAMP, ONK_OUT_VAR } };
static const onk_port checker_ports[] = { { T_STAMP, ONK_IN_VAR }, { T_TORN, ONK_OUT_VAR }, { T_CHECKED, ONK_OUT_VAR } };
static const onk_task torn_tasks[] = {
    { .name = "writer", .module = &mod_stamp_writer, .subsystem = 0, .ports = writer_ports, .n_ports = 1,
      .divisor = 1, .event_var = -1 },
    { .name = "checker", .module = &mod_stamp_checker, .subsystem = 1, .ports = checker_ports, .n_ports = 3,
      .divisor = 1, .event_var = -1 },
};
static const onk_job torn_writer_jobs[] = {
    { .name = "write", .tasks = only0, .n_tasks = 1, .post = { .writer = -1, .var = -1 } },
};
static const onk_job torn_checker_jobs[] = {
    { .name = "check", .tasks = only1, .n_tasks = 1, .post = { .writer = 1, .var = T_CHECKED, .op = ONK_OP_GE, .value = 20000 } },
};
static const onk_job torn_checker_rt_jobs[] = {
    { .name = "check", .tasks = only1, .n_tasks = 1, .post = { .writer = 1, .var = T_CHECKED, .op = ONK_OP_GE, .value = 3000 } },
};
static const onk_subsystem torn_ss[] = {
    { .name = "writer", .tick_ns = 100000u, .jobs = torn_writer_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1,
      .service = 1 },
    { .name = "checker", .tick_ns = 100000u, .jobs = torn_checker_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
static const onk_subsystem torn_rt_ss[] = {
    { .name = "writer", .tick_ns = 100000u, .jobs = torn_writer_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1,
      .service = 1 },
    { .name = "checker", .tick_ns = 100000u, .jobs = torn_checker_rt_jobs, .n_jobs = 1, .steps = basic_steps, .n_steps = 1 },
};
const onk_program prog_torn = {
    .abi_version = ONK_ABI_VERSION, .name = "torn", .vars = torn_vars, .n_vars = 3, .table_size = 520,
    .tasks = torn_tasks, .n_tasks = 2, .init_order = order01, .subsystems = torn_ss, .n_subsystems = 2,
};
const onk_program prog_torn_rt = {
    .abi_version = ONK_ABI_VERSION, .name = "torn_rt", .vars = torn_vars, .n_vars = 3, .table_size = 520,
    .tasks = torn_tasks, .n_tasks = 2, .init_order = order01, .subsystems = torn_rt_ss, .n_subsystems = 2,
};

/* ===================== prog_fault / prog_fault_clear (modules/fault) ===================== */
/* guard (critical) counts; fault passes x_in to x_out and injects what
 * --set fault.kind=... says.  10 ms ticks; the job ends at guard_n >= 20. */
static const int32_t fault_ndof[] = { 3 };
static const double fault_xin[8] = { 1, 2, 3, 4, 5, 6, 7, 8 };
static const onk_var fault_vars[] = {
    [FV_NDOF] = { .name = "NDOF", .type = ONK_I32, .offset = 0, .capacity = 1, .count = 1, .len_var = -1, .init = fault_ndof },
    [FV_XIN] = { .name = "x_in", .type = ONK_F64, .offset = 8, .capacity = 8, .count = 0, .len_var = FV_NDOF, .init = fault_xin },
    [FV_XOUT] = { .name = "x_out", .type = ONK_F64, .offset = 72, .capacity = 8, .count = 0, .len_var = FV_NDOF },
    [FV_GUARD] = { .name = "guard_n", .type = ONK_I64, .offset = 136, .capacity = 1, .count = 1, .len_var = -1 },
};
static const onk_port fguard_ports[] = { { FV_GUARD, ONK_OUT_VAR } };
static const onk_port fault_ports[] = { { FV_NDOF, ONK_IN_CONST }, { FV_XIN, ONK_IN_VAR }, { FV_XOUT, ONK_OUT_VAR } };
static const double f_one[] = { 1 }, f_zero[] = { 0 }, f_three[] = { 3 };
static const onk_modifier fault_mods[] = { /* as modules/fault/fault.module.yaml */
    { .name = "kind", .kind = ONK_MOD_STRING, .count = 1, .len_var = -1, .str_dflt = "none" },
    { .name = "at_cycle", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = f_zero, .n_dflt = 1, .min = 0, .max = 1e9 },
    { .name = "times", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = f_one, .n_dflt = 1, .min = 0, .max = 1e9 },
    { .name = "elem", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = f_zero, .n_dflt = 1, .min = 0, .max = 1023 },
    { .name = "busy", .kind = ONK_MOD_REAL, .count = 1, .len_var = -1, .dflt = f_three, .n_dflt = 1, .min = 0, .max = 1000 },
    { .name = "clear_after", .kind = ONK_MOD_INT, .count = 1, .len_var = -1, .dflt = f_zero, .n_dflt = 1, .min = 0, .max = 1e6 },
    { .name = "recover", .kind = ONK_MOD_BOOL, .count = 1, .len_var = -1, .dflt = f_zero, .n_dflt = 1, .min = 0, .max = 1 },
};
static const onk_task fault_tasks[] = {
    [F_GUARD] = { .name = "guard", .module = &mod_guard, .ports = fguard_ports, .n_ports = 1, .divisor = 1,
                  .event_var = -1, .critical = 1 },
    [F_FAULT] = { .name = "fault", .module = &mod_fault, .ports = fault_ports, .n_ports = N(fault_ports),
                  .modifiers = fault_mods, .n_modifiers = N(fault_mods), .divisor = 1, .event_var = -1 },
};
static const uint32_t fault_order[] = { F_GUARD, F_FAULT };
static const onk_job fault_jobs[] = {
    { .name = "work", .tasks = fault_order, .n_tasks = 2, .post = { .writer = F_GUARD, .var = FV_GUARD, .op = ONK_OP_GE, .value = 20 },
      .timeout_s = 0.5, .on_error = ONK_ON_ERROR_FAIL },
};
static const onk_job fault_clear_jobs[] = {
    { .name = "work", .tasks = fault_order, .n_tasks = 2, .post = { .writer = F_GUARD, .var = FV_GUARD, .op = ONK_OP_GE, .value = 20 },
      .timeout_s = 0.5, .on_error = ONK_ON_ERROR_CLEAR },
};
static const onk_step fault_steps[] = { { .job = 0, .object = -1 } };
static const onk_subsystem fault_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = fault_jobs, .n_jobs = 1, .steps = fault_steps, .n_steps = 1 },
};
static const onk_subsystem fault_clear_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = fault_clear_jobs, .n_jobs = 1, .steps = fault_steps, .n_steps = 1 },
};
const onk_program prog_fault = {
    .abi_version = ONK_ABI_VERSION, .name = "fault",
    .vars = fault_vars, .n_vars = N(fault_vars), .table_size = 144,
    .tasks = fault_tasks, .n_tasks = N(fault_tasks), .init_order = fault_order,
    .subsystems = fault_ss, .n_subsystems = 1, .default_mode = ONK_MODE_DYNAMIC,
};
const onk_program prog_fault_clear = {
    .abi_version = ONK_ABI_VERSION, .name = "fault_clear",
    .vars = fault_vars, .n_vars = N(fault_vars), .table_size = 144,
    .tasks = fault_tasks, .n_tasks = N(fault_tasks), .init_order = fault_order,
    .subsystems = fault_clear_ss, .n_subsystems = 1, .default_mode = ONK_MODE_DYNAMIC,
};

/* ===================== prog_lenobj: objects checked against NDOF at start-up ===================== */
/* NDOF = 3 (initial value); cons.w[NDOF] takes each step's object; the
 * second step's object has 2 values: a start-up error, before any tick. */
static const uint32_t lo_ndof[] = { 3 };
static const onk_var lenobj_vars[] = {
    { .name = "NDOF", .type = ONK_U32, .offset = 0, .capacity = 1, .count = 1, .len_var = -1, .init = lo_ndof },
    { .name = "gain", .type = ONK_F64, .offset = 8, .capacity = 1, .count = 1, .len_var = -1 },
    { .name = "q", .type = ONK_F64, .offset = 16, .capacity = 8, .count = 0, .len_var = 0 },
};
static const onk_port lenobj_ports[] = { { 0, ONK_IN_CONST }, { 1, ONK_IN_CONST }, { 2, ONK_OUT_VAR } };
static const onk_task lenobj_tasks[] = {
    { .name = "cons", .module = &mod_cconsumer, .ports = lenobj_ports, .n_ports = 3, .modifiers = cons_mods,
      .n_modifiers = 1, .divisor = 1, .event_var = -1 },
};
static const uint32_t lenobj_order[] = { 0 };
static const onk_sink lenobj_sinks[] = { { .task = 0, .modifier = 0 } };
static const onk_job lenobj_jobs[] = {
    { .name = "move", .tasks = lenobj_order, .n_tasks = 1, .post = { .writer = -1, .var = -1 }, .timeout_s = 0.05,
      .sinks = lenobj_sinks, .n_sinks = 1 },
};
static const double lo_v3[] = { 1, 2, 3 }, lo_v2[] = { 1, 2 };
static const onk_object lenobj_objects[] = {
    { .name = "three", .values = lo_v3, .count = 3 },
    { .name = "two", .values = lo_v2, .count = 2 },
};
static const onk_step lenobj_steps[] = { { .job = 0, .object = 0 }, { .job = 0, .object = 1 } };
static const onk_subsystem lenobj_ss[] = {
    { .name = "arm", .tick_ns = MS(10), .jobs = lenobj_jobs, .n_jobs = 1, .steps = lenobj_steps, .n_steps = 2 },
};
const onk_program prog_lenobj = {
    .abi_version = ONK_ABI_VERSION, .name = "lenobj",
    .vars = lenobj_vars, .n_vars = N(lenobj_vars), .table_size = 80,
    .tasks = lenobj_tasks, .n_tasks = 1, .init_order = lenobj_order,
    .subsystems = lenobj_ss, .n_subsystems = 1, .objects = lenobj_objects, .n_objects = 2,
};
