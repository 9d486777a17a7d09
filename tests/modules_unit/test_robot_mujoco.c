/* Unit test of modules/robot_mujoco: Init failures with clear messages, the
 * constants of a URDF robot (NDOF, limits, kin), torques applied as MuJoCo
 * would, sub-steps, actuator clamping, the locally stable hold, bad torques. */
#include "fake_ctx.h"
#include "onika_kin.h"
#include "robot_mujoco.defaults.h"
#include "robot_mujoco.ports.h"

#include <mujoco/mujoco.h>

#define ARM3 ONK_TEST_ROOT "/examples/robots/arm3.urdf"
#define ARM6 ONK_TEST_ROOT "/examples/robots/arm6.urdf"
#define PANDA ONK_TEST_ROOT "/examples/robots/panda/panda.urdf"
#define CAP 8 /* capacity of the NDOF-sized variables */

static void write_file(const char *name, const char *text)
{
    FILE *f = fopen(name, "w");
    if (!f) { printf("cannot write %s\n", name); exit(2); }
    fputs(text, f);
    fclose(f);
}

static const char *BODY = "<worldbody><body><joint name='a' type='hinge'/><geom size='.1' mass='1'/></body></worldbody>";

static void write_models(void)
{
    char buf[2048];
    write_file("bad_syntax.xml", "<mujoco><worldbody><body><geom size='.1'/></worldbody></mujoco>\n");
    write_file("not_xml.xml", "this is not a model\n");
    write_file("bad.urdf", "<robot name='r'><link name='a'/><joint name='j' type='revolute'><parent link='a'/>"
                           "<child link='missing'/></joint></robot>\n");
    snprintf(buf, sizeof buf, "<mujoco>%s<tendon><fixed name='t'><joint joint='a' coef='1'/></fixed></tendon>"
             "<actuator><motor tendon='t'/></actuator></mujoco>", BODY);
    write_file("tendon.xml", buf);
    write_file("ball.xml", "<mujoco><worldbody><body><joint name='b' type='ball'/><geom size='.1' mass='1'/></body>"
                           "</worldbody><actuator><motor joint='b'/></actuator></mujoco>");
    write_file("ball_only.xml", "<mujoco><worldbody><body><joint name='b' type='ball'/><geom size='.1' mass='1'/>"
                                "</body></worldbody></mujoco>");
    snprintf(buf, sizeof buf, "<mujoco>%s<actuator><position joint='a' kp='10'/></actuator></mujoco>", BODY);
    write_file("servo.xml", buf);
    snprintf(buf, sizeof buf, "<mujoco>%s<actuator><motor joint='a'/><motor joint='a'/></actuator></mujoco>", BODY);
    write_file("twice.xml", buf);
    snprintf(buf, sizeof buf, "<mujoco>%s<actuator><motor joint='a' gear='0'/></actuator></mujoco>", BODY);
    write_file("zero_gear.xml", buf);
    /* 2 kg slide, gear 2, ctrl limited to 0.25 (0.5 N), timestep 0.001 (2 sub-steps at 500 Hz) */
    write_file("slide.xml", "<mujoco><option timestep='0.001' gravity='0 0 -9.81'/><worldbody><body>"
                            "<joint name='s' type='slide' axis='1 0 0'/><geom size='.1' mass='2'/></body></worldbody>"
                            "<actuator><motor joint='s' gear='2' ctrllimited='true' ctrlrange='-0.25 0.25'/>"
                            "</actuator></mujoco>");
    /* a URDF whose base has two child joints: not a serial chain */
    write_file("tree.urdf",
               "<robot name='tree'><link name='base'/>"
               "<joint name='j1' type='revolute'><parent link='base'/><child link='l1'/><axis xyz='0 0 1'/>"
               "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
               "<link name='l1'><inertial><mass value='1'/><inertia ixx='0.01' iyy='0.01' izz='0.01' ixy='0' ixz='0' iyz='0'/></inertial></link>"
               "<joint name='j2' type='revolute'><parent link='base'/><child link='l2'/><axis xyz='0 0 1'/>"
               "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
               "<link name='l2'><inertial><mass value='1'/><inertia ixx='0.01' iyy='0.01' izz='0.01' ixy='0' ixz='0' iyz='0'/></inertial></link>"
               "</robot>\n");
    /* a pendulum URDF with MuJoCo's gravity set to 3 m/s^2 and a continuous joint */
    write_file("pend.urdf",
               "<robot name='pend'><mujoco><option timestep='0.002' gravity='0 0 -3'/></mujoco><link name='base'/>"
               "<joint name='swing' type='continuous'><parent link='base'/><child link='bob'/><axis xyz='0 1 0'/>"
               "<limit effort='5' velocity='2'/></joint>"
               "<link name='bob'><inertial><origin xyz='0.5 0 0'/><mass value='2'/>"
               "<inertia ixx='0.001' iyy='0.001' izz='0.001' ixy='0' ixz='0' iyz='0'/></inertial></link>"
               "</robot>\n");
}

static fake *make(const char *model, double dt, uint32_t cap)
{
    fake *f = fake_new(robot_mujoco_N_PORTS, robot_mujoco_N_MODS, cap, dt);
    f->plen[robot_mujoco_PORT_NDOF] = f->plen[robot_mujoco_PORT_NKIN] = 1;
    f->plen[robot_mujoco_PORT_kin] = ONK_KIN_CAPACITY;
    f->mstr[robot_mujoco_MOD_model] = model;
    f->mval[robot_mujoco_MOD_hold_kp][0] = robot_mujoco_DEFAULT_hold_kp; /* what a job gets by default */
    f->mval[robot_mujoco_MOD_hold_kd][0] = robot_mujoco_DEFAULT_hold_kd;
    return f;
}

/* After Init, the runtime fixes the NDOF-sized ports at the length Init wrote. */
static void resolve(fake *f)
{
    uint32_t n = (uint32_t)I32(f, robot_mujoco_PORT_NDOF)[0];
    const int sized[] = {robot_mujoco_PORT_q_min, robot_mujoco_PORT_q_max, robot_mujoco_PORT_q_home,
                         robot_mujoco_PORT_q, robot_mujoco_PORT_qd, robot_mujoco_PORT_tau};
    for (size_t i = 0; i < sizeof sized / sizeof sized[0]; i++) f->plen[sized[i]] = n;
    f->plen[robot_mujoco_PORT_kin] = (uint32_t)I32(f, robot_mujoco_PORT_NKIN)[0];
}

/* Init must fail with a one-line message containing each of want[]; Kill must be safe. */
static void init_fails(fake *f, const char *want1, const char *want2)
{
    CHECK(robot_mujoco_init(&f->c) == ONK_ERR);
    printf("  init(%s) -> \"%s\"\n", onk_mod_str(&f->c, robot_mujoco_MOD_model), f->c.errmsg);
    CHECK_STR(f->c.errmsg, want1);
    if (want2) CHECK_STR(f->c.errmsg, want2);
    CHECK(one_line(f->c.errmsg));
    CHECK(robot_mujoco_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
}

static void test_init_failures(void)
{
    init_fails(make("", 0.002, CAP), "modifier 'model' is empty", NULL);
    init_fails(make(NULL, 0.002, CAP), "modifier 'model' is empty", NULL);
    /* missing or malformed files: the file name and the cause */
    init_fails(make("/nonexistent/arm.urdf", 0.002, CAP), "'/nonexistent/arm.urdf'", "No such file or directory");
    init_fails(make("bad_syntax.xml", 0.002, CAP), "'bad_syntax.xml'", "XML");
    init_fails(make("not_xml.xml", 0.002, CAP), "'not_xml.xml'", "XML");
    init_fails(make("bad.urdf", 0.002, CAP), "'bad.urdf'", "URDF joint parent or child missing");
    init_fails(make(".", 0.002, CAP), "'.'", NULL); /* a folder */
    init_fails(make(ARM3, 0.003, CAP), "task period 0.003 s is not an integer multiple of the model's timestep 0.002 s",
               NULL);
    init_fails(make(ARM3, 0.0025, CAP), "not an integer multiple", NULL);
    init_fails(make(ARM3, 0.002, 2), "the model has 3 driven joints, but the joint variables hold at most 2", NULL);
    init_fails(make("tendon.xml", 0.002, CAP), "actuator 0 does not drive a joint", NULL);
    init_fails(make("ball.xml", 0.002, CAP), "not a hinge or slide joint", NULL);
    init_fails(make("ball_only.xml", 0.002, CAP), "neither actuators nor hinge or slide joints", NULL);
    init_fails(make("servo.xml", 0.002, CAP), "not a plain torque/force actuator", NULL);
    init_fails(make("twice.xml", 0.002, CAP), "actuators 0 and 1 drive the same joint", NULL);
    init_fails(make("zero_gear.xml", 0.002, CAP), "zero gear or gain", NULL);
    init_fails(make("tree.urdf", 0.002, CAP), "link 'base' has several child joints with moving joints below them",
               "modifier tip");
    fake *f = make(ARM3, 0.002, CAP);
    f->plen[robot_mujoco_PORT_kin] = 4;
    init_fails(f, "kin holds 4 values, at least 11 are needed", NULL);
    f = make(ARM3, 0.002, CAP);
    f->plen[robot_mujoco_PORT_kin] = 50;
    init_fails(f, "too many joints for kin's capacity of 50", NULL);
}

static void test_urdf_constants(void)
{
    fake *f = make(ARM3, 0.002, CAP);
    CHECK(robot_mujoco_init(&f->c) == ONK_OK);
    CHECK(I32(f, robot_mujoco_PORT_NDOF)[0] == 3);
    CHECK(I32(f, robot_mujoco_PORT_NKIN)[0] == ONK_KIN_SIZE(3));
    const double lo[3] = {-2.6, -1.7, -2.3}, effort[3] = {20, 30, 15};
    double *kin = P(f, robot_mujoco_PORT_kin);
    for (int j = 0; j < 3; j++) {
        NEAR(P(f, robot_mujoco_PORT_q_min)[j], lo[j], 1e-12);
        NEAR(P(f, robot_mujoco_PORT_q_max)[j], -lo[j], 1e-12);
        NEAR(P(f, robot_mujoco_PORT_q)[j], 0, 0); /* qpos0 */
        NEAR(kin[ONK_KIN_JOINT(j) + ONK_KJ_EFFORT], effort[j], 0);
        NEAR(kin[ONK_KIN_JOINT(j) + ONK_KJ_DAMPING], 0.5, 0);
        NEAR(kin[ONK_KIN_JOINT(j) + ONK_KJ_LOWER], lo[j], 0);
    }
    NEAR(kin[0], ONK_KIN_VERSION, 0);
    NEAR(kin[1], 3, 0);
    NEAR(kin[2], 0, 0); NEAR(kin[3], 0, 0); NEAR(kin[4], -9.81, 1e-12);
    NEAR(kin[ONK_KIN_JOINT(1) + ONK_KJ_XYZ + 2], 0.12, 1e-12);  /* shoulder 0.12 m above the yaw joint */
    NEAR(kin[ONK_KIN_JOINT(1) + ONK_KJ_AXIS + 1], 1, 1e-12);    /* about y */
    NEAR(kin[ONK_KIN_TOOL(3) + 2], 0.295, 1e-12);               /* hand 0.25 + tool 0.045 */
    NEAR(kin[ONK_KIN_JOINT(2) + ONK_KJ_MASS], 0.81, 1e-12);     /* forearm + hand (merged) */
    CHECK(robot_mujoco_kill(&f->c) == ONK_OK);
    free(f);

    f = make(ARM6, 0.002, CAP);
    CHECK(robot_mujoco_init(&f->c) == ONK_OK);
    CHECK(I32(f, robot_mujoco_PORT_NDOF)[0] == 6);
    CHECK(I32(f, robot_mujoco_PORT_NKIN)[0] == ONK_KIN_SIZE(6));
    NEAR(P(f, robot_mujoco_PORT_q_max)[5], 3.0, 1e-12);
    CHECK(robot_mujoco_kill(&f->c) == ONK_OK);
    free(f);

    /* gravity from the MuJoCo model; a continuous joint is unlimited */
    f = make("pend.urdf", 0.002, CAP);
    CHECK(robot_mujoco_init(&f->c) == ONK_OK);
    CHECK(I32(f, robot_mujoco_PORT_NDOF)[0] == 1);
    kin = P(f, robot_mujoco_PORT_kin);
    NEAR(kin[4], -3, 1e-12);
    NEAR(P(f, robot_mujoco_PORT_q_min)[0], -1e3, 0);
    NEAR(P(f, robot_mujoco_PORT_q_max)[0], 1e3, 0);
    resolve(f);
    CHECK(robot_mujoco_on(&f->c) == ONK_OK);
    /* the bob hangs horizontally: gravity torque m g r = 2 * 3 * 0.5 = 3 N*m about +y
     * (a mass at +x pulled down along -z turns the pendulum positively about y); a
     * command of -100 N*m is clamped to the effort limit 5: net -2 N*m on I = 0.501 */
    P(f, robot_mujoco_PORT_tau)[0] = -100;
    CHECK(robot_mujoco_cycle(&f->c) == ONK_OK);
    NEAR(P(f, robot_mujoco_PORT_qd)[0], (3.0 - 5.0) / 0.501 * 0.002, 1e-9);
    P(f, robot_mujoco_PORT_tau)[0] = -3; /* exact compensation: velocity unchanged */
    double v = P(f, robot_mujoco_PORT_qd)[0];
    CHECK(robot_mujoco_cycle(&f->c) == ONK_OK);
    NEAR(P(f, robot_mujoco_PORT_qd)[0], v, 1e-6);
    CHECK(robot_mujoco_kill(&f->c) == ONK_OK);
    free(f);
}

/* Torques on arm3.urdf against a reference MuJoCo simulation of the same
 * file (URDF: no actuators, tau -> qfrc_applied clamped to the effort limits);
 * then the hold during a reconfiguration and a non-finite torque. */
static void test_urdf_cycle_and_hold(double hold_kp, double hold_kd)
{
    fake *f = make(ARM3, 0.002, CAP);
    f->mval[robot_mujoco_MOD_hold_kp][0] = hold_kp;
    f->mval[robot_mujoco_MOD_hold_kd][0] = hold_kd;
    printf("  hold gains kp %g, kd %g\n", hold_kp, hold_kd);
    CHECK(robot_mujoco_init(&f->c) == ONK_OK);
    resolve(f);
    CHECK(robot_mujoco_on(&f->c) == ONK_OK);
    char err[1000];
    mjModel *m = mj_loadXML(ARM3, NULL, err, sizeof err);
    CHECK(m != NULL);
    if (!m) { printf("%s\n", err); free(f); return; }
    mjData *d = mj_makeData(m);
    mj_forward(m, d);
    double *tau = P(f, robot_mujoco_PORT_tau), *q = P(f, robot_mujoco_PORT_q), *qd = P(f, robot_mujoco_PORT_qd);
    tau[0] = 1.0; tau[1] = -100.0; tau[2] = 1000.0; /* the last two beyond the effort limits 30, 15 */
    for (int k = 0; k < 20; k++) { /* 0.04 s: fast, but still inside the joint limits */
        CHECK(robot_mujoco_cycle(&f->c) == ONK_OK);
        d->qfrc_applied[0] = 1.0; d->qfrc_applied[1] = -30.0; d->qfrc_applied[2] = 15.0;
        mj_step(m, d);
    }
    for (int j = 0; j < 3; j++) {
        NEAR(q[j], d->qpos[j], 1e-12);
        NEAR(qd[j], d->qvel[j], 1e-12);
    }
    CHECK(fabs(q[1]) > 0.05); /* it did move */
    printf("  after 0.04 s of torque: q = %.4f %.4f %.4f, qd = %.3f %.3f %.3f\n", q[0], q[1], q[2], qd[0], qd[1], qd[2]);

    /* Reconfiguration: tau is ignored, the pose when the flag was first seen is
     * held (PD + bias compensation), and the hold is locally stable. */
    double held[3] = {q[0], q[1], q[2]};
    fake_set_reconfiguring(1);
    tau[0] = tau[1] = tau[2] = 20.0;
    double dev = 0, late_dev = 0;
    for (int k = 0; k < 1000; k++) {
        CHECK(robot_mujoco_cycle(&f->c) == ONK_OK);
        for (int j = 0; j < 3; j++) {
            dev = fmax(dev, fabs(q[j] - held[j]));
            if (k >= 500) late_dev = fmax(late_dev, fabs(q[j] - held[j]));
        }
    }
    double vmax = fmax(fabs(qd[0]), fmax(fabs(qd[1]), fabs(qd[2])));
    printf("  2 s hold: max deviation %.4f rad, in the second second %.2e rad, final |qd| %.2e rad/s\n", dev,
           late_dev, vmax);
    CHECK(dev < 0.6);       /* stops from several rad/s against the effort limits */
    CHECK(late_dev < 5e-3); /* and stays on the captured pose */
    CHECK(vmax < 1e-3);     /* at rest: the hold is locally stable */
    fake_set_reconfiguring(0);

    /* flag cleared: tau applies again */
    tau[0] = tau[1] = tau[2] = 0.0;
    CHECK(robot_mujoco_cycle(&f->c) == ONK_OK);

    /* A non-finite torque: the arm is held for that cycle, the error names the joint. */
    tau[1] = NAN;
    double before[3] = {q[0], q[1], q[2]};
    CHECK(robot_mujoco_cycle(&f->c) == ONK_ERR);
    printf("  NaN tau -> \"%s\"\n", f->c.errmsg);
    CHECK_STR(f->c.errmsg, "tau[1] (joint shoulder) is not finite");
    CHECK(one_line(f->c.errmsg));
    for (int j = 0; j < 3; j++) CHECK(isfinite(q[j]) && fabs(q[j] - before[j]) < 1e-2);
    CHECK(robot_mujoco_error(&f->c) == ONK_ERR);
    CHECK(robot_mujoco_clear(&f->c) == ONK_OK);
    tau[1] = INFINITY;
    CHECK(robot_mujoco_cycle(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "tau[1]");
    tau[1] = 0;
    CHECK(robot_mujoco_cycle(&f->c) == ONK_OK);
    CHECK(robot_mujoco_off(&f->c) == ONK_OK);
    CHECK(robot_mujoco_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    CHECK(robot_mujoco_kill(&f->c) == ONK_OK);
    mj_deleteData(d);
    mj_deleteModel(m);
    free(f);
}

/* MJCF with a motor: gear 2, ctrlrange, 2 sub-steps per cycle. */
static void test_mjcf_actuator(void)
{
    fake *f = make("slide.xml", 0.002, CAP);
    CHECK(robot_mujoco_init(&f->c) == ONK_OK);
    CHECK(I32(f, robot_mujoco_PORT_NDOF)[0] == 1);
    NEAR(P(f, robot_mujoco_PORT_q_min)[0], -1e3, 0);
    NEAR(P(f, robot_mujoco_PORT_q_max)[0], 1e3, 0);
    /* an MJCF model: a table without joints */
    CHECK(I32(f, robot_mujoco_PORT_NKIN)[0] == ONK_KIN_SIZE(0));
    NEAR(P(f, robot_mujoco_PORT_kin)[0], ONK_KIN_VERSION, 0);
    NEAR(P(f, robot_mujoco_PORT_kin)[1], 0, 0);
    NEAR(P(f, robot_mujoco_PORT_kin)[4], -9.81, 1e-12);
    resolve(f);
    CHECK(robot_mujoco_on(&f->c) == ONK_OK);
    double *tau = P(f, robot_mujoco_PORT_tau), *q = P(f, robot_mujoco_PORT_q), *qd = P(f, robot_mujoco_PORT_qd);
    /* 0.4 N: ctrl 0.2 (in range), 0.2 m/s^2 on 2 kg; two semi-implicit Euler steps of 1 ms */
    tau[0] = 0.4;
    CHECK(robot_mujoco_cycle(&f->c) == ONK_OK);
    NEAR(qd[0], 0.2 * 0.002, 1e-12);
    NEAR(q[0], 0.2 * 1e-6 * 3, 1e-12);
    /* 10 N asked: ctrl clamped to 0.25, 0.5 N, 0.25 m/s^2 */
    tau[0] = 10;
    CHECK(robot_mujoco_cycle(&f->c) == ONK_OK);
    NEAR(qd[0], 0.2 * 0.002 + 0.25 * 0.002, 1e-12);
    tau[0] = -10;
    CHECK(robot_mujoco_cycle(&f->c) == ONK_OK);
    NEAR(qd[0], 0.2 * 0.002, 1e-12);
    CHECK(robot_mujoco_kill(&f->c) == ONK_OK);
    free(f);
}

/* The start of robot_state (robot_mujoco.c): this white-box test reads the
 * simulation's state, to see the joints off the chain held. */
typedef struct {
    mjModel *m;
    mjData *d;
} robot_state_head;

/* The Panda, a tree (two moving fingers on its hand): a tip is needed; with
 * tip fer_hand, the arm's 7 joints are driven, the fingers held at 0 (their
 * lower limit) and their masses merged into link 7's body; q0 is the start
 * pose, within the limits. */
static double s_frictionloss(fake *f, const char *joint)
{
    robot_state_head *s = (robot_state_head *)f->c.state;
    return s->m->dof_frictionloss[s->m->jnt_dofadr[mj_name2id(s->m, mjOBJ_JOINT, joint)]];
}

static void test_tree_tip_q0(void)
{
    init_fails(make(PANDA, 0.002, CAP), "link 'fer_hand' has several child joints with moving joints below them",
               "('fer_finger_joint1', 'fer_finger_joint2')");
    fake *f = make(PANDA, 0.002, CAP);
    f->mstr[robot_mujoco_MOD_tip] = "fer_link9";
    init_fails(f, "tip 'fer_link9' (modifier tip) is not a link", "fer_hand_tcp");
    f = make("slide.xml", 0.002, CAP);
    f->mstr[robot_mujoco_MOD_tip] = "hand";
    init_fails(f, "modifier tip ('hand') names a link of a URDF's tree", "a model with actuators");
    f = make(PANDA, 0.002, CAP);
    f->mstr[robot_mujoco_MOD_tip] = "fer_hand";
    f->mval[robot_mujoco_MOD_q0][0] = 0.5; /* one value, for every joint: joint 4's range is [-3.0718, -0.0698] */
    init_fails(f, "q0[3] (joint fer_joint4) is 0.5, outside its limits [-3.0718, -0.0698]", NULL);
    f = make(PANDA, 0.002, CAP);
    f->mstr[robot_mujoco_MOD_tip] = "fer_hand";
    f->mlen[robot_mujoco_MOD_q0] = 2;
    f->mval[robot_mujoco_MOD_q0][0] = 0.1;
    init_fails(f, "q0 has 2 values, but the model has NDOF=7 joints", NULL);

    const double ready[7] = {0, -0.785, 0, -2.356, 0, 1.571, 0.785};
    f = make(PANDA, 0.002, CAP);
    f->mstr[robot_mujoco_MOD_tip] = "fer_hand";
    f->mlen[robot_mujoco_MOD_q0] = 7;
    for (int j = 0; j < 7; j++) f->mval[robot_mujoco_MOD_q0][j] = ready[j];
    CHECK(robot_mujoco_init(&f->c) == ONK_OK);
    CHECK(I32(f, robot_mujoco_PORT_NDOF)[0] == 7);
    double *kin = P(f, robot_mujoco_PORT_kin);
    NEAR(kin[1], 7, 0);
    for (int j = 0; j < 7; j++) NEAR(P(f, robot_mujoco_PORT_q)[j], ready[j], 0);
    for (int j = 0; j < 7; j++) NEAR(P(f, robot_mujoco_PORT_q_home)[j], ready[j], 0); /* home is the start pose */
    NEAR(kin[ONK_KIN_JOINT(0) + ONK_KJ_FRICTION], 0.2, 0); /* <dynamics friction="0.2">: MuJoCo's frictionloss */
    NEAR(s_frictionloss(f, "fer_joint1"), 0.2, 0);
    NEAR(kin[ONK_KIN_JOINT(6) + ONK_KJ_MASS], 0.35973 + 0.6544 + 2 * 0.0291, 1e-12); /* link 7, hand, fingers */
    NEAR(kin[ONK_KIN_TOOL(7) + 2], 0.107, 1e-12); /* the hand's frame: the flange, 0.107 m along link 7's z */
    NEAR(P(f, robot_mujoco_PORT_q_max)[3], -0.0698, 1e-12);
    resolve(f);
    CHECK(robot_mujoco_on(&f->c) == ONK_OK);
    /* 1 s with the arm's gravity torques applied (MuJoCo's, at the start pose): the fingers stay closed */
    robot_state_head *s = (robot_state_head *)f->c.state;
    int fingers[2] = {mj_name2id(s->m, mjOBJ_JOINT, "fer_finger_joint1"), mj_name2id(s->m, mjOBJ_JOINT, "fer_finger_joint2")};
    CHECK(fingers[0] >= 0 && fingers[1] >= 0);
    int dof[7];
    for (int j = 0; j < 7; j++) {
        char name[16];
        snprintf(name, sizeof name, "fer_joint%d", j + 1);
        dof[j] = s->m->jnt_dofadr[mj_name2id(s->m, mjOBJ_JOINT, name)];
    }
    double worst = 0;
    for (int k = 0; k < 500; k++) {
        for (int j = 0; j < 7; j++) P(f, robot_mujoco_PORT_tau)[j] = s->d->qfrc_bias[dof[j]];
        CHECK(robot_mujoco_cycle(&f->c) == ONK_OK);
        for (int i = 0; i < 2; i++) {
            double q = s->d->qpos[s->m->jnt_qposadr[fingers[i]]];
            worst = fabs(q) > worst ? fabs(q) : worst;
        }
    }
    printf("  panda: fingers within %.3g m of 0 over 1 s; q[3] %.6f (q0 %.6f)\n", worst, P(f, robot_mujoco_PORT_q)[3],
           ready[3]);
    CHECK(worst < 1e-3);
    CHECK(robot_mujoco_kill(&f->c) == ONK_OK);
    free(f);
}

int main(void)
{
    write_models();
    test_init_failures();
    test_urdf_constants();
    /* gains a job could set (kd dt / I < 2 for the upright arm's ~0.013 kg m^2 yaw inertia) */
    test_urdf_cycle_and_hold(200, 4);
    /* the descriptor's defaults, what every job gets */
    test_urdf_cycle_and_hold(robot_mujoco_DEFAULT_hold_kp, robot_mujoco_DEFAULT_hold_kd);
    test_mjcf_actuator();
    test_tree_tip_q0();
    return fake_report();
}
