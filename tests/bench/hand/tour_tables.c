/* tour_tables.c - the tables of examples/apps/tour.app.yaml written by hand
 * (tests/bench, figure 6: compile time of the generated tour.c against this
 * file).  The same tables as the generated program, written compactly,
 * as a person would. */
#include "onika.h"

#define N(a) ((uint32_t)(sizeof(a) / sizeof((a)[0])))

ONK_MODULE_DECLARE(joint_hold); ONK_MODULE_DECLARE(joint_pid); ONK_MODULE_DECLARE(joint_traj);
ONK_MODULE_DECLARE(logger); ONK_MODULE_DECLARE(robot_mujoco); ONK_MODULE_DECLARE(timer);
static const onk_module m_hold = ONK_MODULE_TABLE(joint_hold), m_pid = ONK_MODULE_TABLE(joint_pid),
    m_traj = ONK_MODULE_TABLE(joint_traj), m_log = ONK_MODULE_TABLE(logger),
    m_robot = ONK_MODULE_TABLE(robot_mujoco), m_timer = ONK_MODULE_TABLE(timer);

enum { NDOF, NKIN, KIN, Q, Q_ERR, Q_MAX, Q_MIN, Q_REF, QD, QD_REF, TAU, TIMER_DONE, TRAJ_DONE };
#define V(n, t, o, c, l, u) { n, t, o, c, c, l, NULL, u }
static const onk_var vars[] = {
    V("NDOF", ONK_I32, 0, 1, -1, NULL), V("NKIN", ONK_I32, 4, 1, -1, NULL), V("kin", ONK_F64, 8, 1024, NKIN, NULL),
    V("q", ONK_F64, 8200, 32, NDOF, "rad"), V("q_err", ONK_F64, 8456, 1, -1, "rad"), V("q_max", ONK_F64, 8464, 32, NDOF, "rad"),
    V("q_min", ONK_F64, 8720, 32, NDOF, "rad"), V("q_ref", ONK_F64, 8976, 32, NDOF, "rad"), V("qd", ONK_F64, 9232, 32, NDOF, "rad/s"),
    V("qd_ref", ONK_F64, 9488, 32, NDOF, "rad/s"), V("tau", ONK_F64, 9744, 32, NDOF, "N*m"),
    V("timer_done", ONK_BOOL, 10000, 1, -1, NULL), V("traj_done", ONK_BOOL, 10001, 1, -1, NULL),
};

static const onk_port p_robot[] = { { NDOF, ONK_OUT_CONST }, { Q_MIN, ONK_OUT_CONST }, { Q_MAX, ONK_OUT_CONST },
    { Q, ONK_OUT_BOTH }, { QD, ONK_OUT_VAR }, { TAU, ONK_IN_VAR }, { NKIN, ONK_OUT_CONST }, { KIN, ONK_OUT_CONST } };
static const onk_port p_traj[] = { { NDOF, ONK_IN_CONST }, { Q_MIN, ONK_IN_CONST }, { Q_MAX, ONK_IN_CONST },
    { Q, ONK_IN_VAR }, { Q_REF, ONK_OUT_VAR }, { QD_REF, ONK_OUT_VAR }, { TRAJ_DONE, ONK_OUT_VAR } };
static const onk_port p_pid[] = { { NDOF, ONK_IN_CONST }, { Q, ONK_IN_VAR }, { QD, ONK_IN_VAR }, { Q_REF, ONK_IN_VAR },
    { QD_REF, ONK_IN_VAR }, { TAU, ONK_OUT_VAR }, { Q_ERR, ONK_OUT_VAR } };
static const onk_port p_hold[] = { { NDOF, ONK_IN_CONST }, { Q, ONK_IN_VAR }, { Q_REF, ONK_OUT_VAR }, { QD_REF, ONK_OUT_VAR } };
static const onk_port p_timer[] = { { TIMER_DONE, ONK_OUT_VAR } };
static const onk_port p_log[] = { { NDOF, ONK_IN_CONST }, { Q, ONK_IN_VAR }, { Q_REF, ONK_IN_VAR }, { TAU, ONK_IN_VAR } };

static const double d200 = 200, d20 = 20, d1_5 = 1.5, d400 = 400, d4 = 4, d2000 = 2000, d50 = 50, d0 = 0, d2 = 2;
#define R(n, c, l, d, lo, hi) { n, ONK_MOD_REAL, c, l, d, 1, NULL, lo, hi, NULL, 0 }     /* one default value */
#define RL(n, c, l, d, lo, hi) { n, ONK_MOD_REAL, c, l, d, 1, NULL, lo, hi, NULL, 1 }    /* the same, live */
#define R0(n, c, l, lo, hi) { n, ONK_MOD_REAL, c, l, NULL, 0, NULL, lo, hi, NULL, 0 }  /* none: zeros or the object */
static const onk_modifier m_robot_mods[] = {
    { "model", ONK_MOD_PATH, 1, -1, NULL, 0, "../../work/main/examples/robots/arm3.urdf", 0, 0, NULL, 0 },
    RL("hold_kp", 1, -1, &d200, 0, 1e5), RL("hold_kd", 1, -1, &d20, 0, 1e4) };
static const onk_modifier m_traj_mods[] = { R0("goal", 32, NDOF, -6.2832, 6.2832), R("duration", 1, -1, &d1_5, 0.01, 600) };
static const onk_modifier m_pid_mods[] = { RL("kp", 32, NDOF, &d400, 0, 1e5), RL("kd", 32, NDOF, &d4, 0, 1e4),
    RL("ki", 32, NDOF, &d2000, 0, 1e5), RL("tau_max", 32, NDOF, &d50, 0, 1e4) };
static const onk_modifier m_timer_mods[] = { R0("duration", 1, -1, 0, 86400) };
static const onk_modifier m_home_mods[] = { R("goal", 32, NDOF, &d0, -6.2832, 6.2832), R("duration", 1, -1, &d2, 0.01, 600) };
static const onk_modifier m_log_mods[] = { { "file", ONK_MOD_STRING, 1, -1, NULL, 0, "home_log.csv", 0, 0, NULL, 0 } };

#define T(n, m, p, mods, div, crit) { n, &m, 0, p, N(p), mods, N(mods), div, ONK_EV_JOB_START, -1, crit }
static const onk_task tasks[] = {
    T("robot", m_robot, p_robot, m_robot_mods, 1, 1), T("traj", m_traj, p_traj, m_traj_mods, 1, 0),
    T("pid", m_pid, p_pid, m_pid_mods, 1, 0),
    { "hold", &m_hold, 0, p_hold, N(p_hold), NULL, 0, 1, ONK_EV_JOB_START, -1, 0 },
    T("timer", m_timer, p_timer, m_timer_mods, 5, 0), T("traj@home", m_traj, p_traj, m_home_mods, 1, 0),
    T("log", m_log, p_log, m_log_mods, 10, 0),
};
static const uint32_t init_order[] = { 0, 1, 2, 3, 4, 5, 6 };

static const uint32_t j_move[] = { 0, 1, 2 }, j_hold[] = { 0, 3, 2, 4 }, j_home[] = { 0, 5, 2, 6 };
static const onk_sink s_move[] = { { 1, 0 } }, s_hold[] = { { 4, 0 } };
static const onk_job jobs[] = {
    { "move_to", j_move, N(j_move), { TRAJ_DONE, 1, 0, ONK_OP_TRUE, 0 }, 10, s_move, N(s_move), ONK_ON_ERROR_FAIL, NULL, 0, NULL, 0 },
    { "hold", j_hold, N(j_hold), { TIMER_DONE, 4, 0, ONK_OP_TRUE, 0 }, 600, s_hold, N(s_hold), ONK_ON_ERROR_FAIL, NULL, 0, NULL, 0 },
    { "home", j_home, N(j_home), { TRAJ_DONE, 5, 0, ONK_OP_TRUE, 0 }, 10, NULL, 0, ONK_ON_ERROR_FAIL, NULL, 0, NULL, 0 },
};
static const onk_step steps[] = { { 0, 0 }, { 1, 1 }, { 0, 2 }, { 1, 3 }, { 0, 4 }, { 2, -1 } };

static const double o0[] = { 0.6, -0.4, 0.9 }, o1[] = { 0.5 }, o2[] = { -0.5, 0.3, -0.6 }, o4[] = { 0.3, 0.8, 0.2 };
static const onk_object objects[] = { { "goal 1", o0, 3 }, { "pause", o1, 1 }, { "goal 2", o2, 3 },
                                      { "pause", o1, 1 }, { "goal 3", o4, 3 } };

static const onk_subsystem subsystems[] = { { "arm", 2000000u, jobs, N(jobs), steps, N(steps), 0 } };

const onk_program onk_generated_program = { ONK_ABI_VERSION, "tour", vars, N(vars), 10008, tasks, N(tasks), init_order,
                                            subsystems, N(subsystems), objects, N(objects), ONK_MODE_DYNAMIC,
                                            NULL, 0 };

int main(int argc, char **argv) { return onk_main(&onk_generated_program, argc, argv); }
