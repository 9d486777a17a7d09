/* Unit test of modules/world_mujoco: the arms found by joint-name prefixes,
 * Init failures, torques to motors or to free joints, the hold of both arms,
 * a bad torque holding one arm only. */
#include "fake_ctx.h"
#include "world_mujoco.defaults.h"
#include "world_mujoco.ports.h"

#include <mujoco/mujoco.h>

#define SCENE ONK_TEST_ROOT "/examples/scenes/two_arms.xml"
#define CAP 8

static void write_file(const char *name, const char *text)
{
    FILE *f = fopen(name, "w");
    if (!f) { printf("cannot write %s\n", name); exit(2); }
    fputs(text, f);
    fclose(f);
}

/* A small world: left arm = a motor-driven slide (gear 2, ctrl within 0.25)
 * and a free hinge; right arm = a slide without actuator; a ball joint named
 * like the left arm (not an arm joint); a passive slide with a motor of its own. */
#define WORLD_HEAD "<mujoco><compiler angle='radian'/><option timestep='0.001' gravity='0 0 0'/><worldbody>"                            \
    "<body><joint name='left_slide' type='slide' axis='1 0 0' limited='true' range='-0.5 0.5'/><geom size='.1' mass='2'/></body>" \
    "<body pos='1 0 0'><joint name='right_slide' type='slide' axis='1 0 0'/><geom size='.1' mass='4'/></body>"      \
    "<body pos='2 0 0'><joint name='left_ball' type='ball'/><geom size='.1' mass='1'/></body>"                       \
    "<body pos='3 0 0'><joint name='left_hinge2' type='hinge' axis='0 0 1' limited='true' range='-1 1'/><geom size='.1' mass='1'/></body>" \
    "<body pos='4 0 0'><joint name='other' type='slide' axis='1 0 0'/><geom size='.1' mass='1'/></body>"             \
    "</worldbody><actuator>"

static void write_models(void)
{
    write_file("world.xml", WORLD_HEAD "<motor joint='left_slide' gear='2' ctrllimited='true' ctrlrange='-0.25 0.25'/>"
                                       "<motor joint='other'/></actuator></mujoco>");
    write_file("servo_world.xml", WORLD_HEAD "<position joint='left_hinge2' kp='5'/></actuator></mujoco>");
    write_file("twice_world.xml", WORLD_HEAD "<motor joint='right_slide'/><motor joint='right_slide'/></actuator></mujoco>");
    write_file("zero_world.xml", WORLD_HEAD "<motor joint='right_slide' gear='0'/></actuator></mujoco>");
    write_file("broken.xml", "<mujoco><worldbody></mujoco>");
}

static fake *make(const char *model, double dt, uint32_t cap)
{
    fake *f = fake_new(world_mujoco_N_PORTS, world_mujoco_N_MODS, cap, dt);
    f->plen[world_mujoco_PORT_NDOF_left] = f->plen[world_mujoco_PORT_NDOF_right] = 1;
    f->mstr[world_mujoco_MOD_model] = model;
    f->mstr[world_mujoco_MOD_left_prefix] = world_mujoco_DEFAULT_left_prefix;
    f->mstr[world_mujoco_MOD_right_prefix] = world_mujoco_DEFAULT_right_prefix;
    f->mval[world_mujoco_MOD_hold_kp][0] = world_mujoco_DEFAULT_hold_kp;
    f->mval[world_mujoco_MOD_hold_kd][0] = world_mujoco_DEFAULT_hold_kd;
    return f;
}

static void resolve(fake *f)
{
    uint32_t nl = (uint32_t)I32(f, world_mujoco_PORT_NDOF_left)[0], nr = (uint32_t)I32(f, world_mujoco_PORT_NDOF_right)[0];
    const int left[] = {world_mujoco_PORT_q_min_left, world_mujoco_PORT_q_max_left, world_mujoco_PORT_q_left,
                        world_mujoco_PORT_qd_left, world_mujoco_PORT_tau_left};
    const int right[] = {world_mujoco_PORT_q_min_right, world_mujoco_PORT_q_max_right, world_mujoco_PORT_q_right,
                         world_mujoco_PORT_qd_right, world_mujoco_PORT_tau_right};
    for (int i = 0; i < 5; i++) { f->plen[left[i]] = nl; f->plen[right[i]] = nr; }
}

static void init_fails(fake *f, const char *want1, const char *want2)
{
    CHECK(world_mujoco_init(&f->c) == ONK_ERR);
    printf("  init(%s, '%s', '%s') -> \"%s\"\n", onk_mod_str(&f->c, world_mujoco_MOD_model),
           onk_mod_str(&f->c, world_mujoco_MOD_left_prefix), onk_mod_str(&f->c, world_mujoco_MOD_right_prefix),
           f->c.errmsg);
    CHECK_STR(f->c.errmsg, want1);
    if (want2) CHECK_STR(f->c.errmsg, want2);
    CHECK(one_line(f->c.errmsg));
    CHECK(world_mujoco_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    free(f);
}

static void test_init_failures(void)
{
    init_fails(make("", 0.002, CAP), "modifier 'model' is empty", NULL);
    init_fails(make("/nonexistent/world.xml", 0.002, CAP), "'/nonexistent/world.xml'", "No such file or directory");
    init_fails(make("broken.xml", 0.002, CAP), "'broken.xml'", "XML");
    init_fails(make(SCENE, 0.003, CAP), "task period 0.003 s is not an integer multiple of the model's timestep 0.002 s",
               NULL);
    init_fails(make(SCENE, 0.002, 2), "the left arm has 3 joints, but its variables hold at most 2", NULL);
    fake *f = make(SCENE, 0.002, CAP);
    f->mstr[world_mujoco_MOD_left_prefix] = "";
    init_fails(f, "modifier left_prefix is empty", NULL);
    f = make(SCENE, 0.002, CAP);
    f->mstr[world_mujoco_MOD_right_prefix] = NULL;
    init_fails(f, "modifier right_prefix is empty", NULL);
    f = make(SCENE, 0.002, CAP);
    f->mstr[world_mujoco_MOD_right_prefix] = "middle_";
    init_fails(f, "no hinge or slide joint named 'middle_...' (the right arm)", NULL);
    f = make(SCENE, 0.002, CAP);
    f->mstr[world_mujoco_MOD_right_prefix] = "left_s"; /* left_shoulder is in both arms */
    init_fails(f, "joint left_shoulder matches both arm prefixes", NULL);
    f = make("world.xml", 0.002, CAP);
    f->mstr[world_mujoco_MOD_right_prefix] = "left_b"; /* only a ball joint: no arm joint */
    init_fails(f, "no hinge or slide joint named 'left_b...'", NULL);
    init_fails(make("servo_world.xml", 0.002, CAP), "the actuator of joint left_hinge2 is not a plain force actuator",
               NULL);
    init_fails(make("twice_world.xml", 0.002, CAP), "actuators 0 and 1 drive the same joint right_slide", NULL);
    init_fails(make("zero_world.xml", 0.002, CAP), "the actuator of joint right_slide has zero gear or gain", NULL);
}

/* The two-arm scene, default prefixes: constants, torques vs a reference MuJoCo run, the hold. */
static void test_scene(void)
{
    fake *f = make(SCENE, 0.002, CAP);
    CHECK(world_mujoco_init(&f->c) == ONK_OK);
    CHECK(I32(f, world_mujoco_PORT_NDOF_left)[0] == 3);
    CHECK(I32(f, world_mujoco_PORT_NDOF_right)[0] == 3);
    const double lim[3] = {2.6, 1.7, 2.3};
    for (int j = 0; j < 3; j++) {
        NEAR(P(f, world_mujoco_PORT_q_min_left)[j], -lim[j], 1e-12);
        NEAR(P(f, world_mujoco_PORT_q_max_left)[j], lim[j], 1e-12);
        NEAR(P(f, world_mujoco_PORT_q_min_right)[j], -lim[j], 1e-12);
        NEAR(P(f, world_mujoco_PORT_q_max_right)[j], lim[j], 1e-12);
    }
    resolve(f);
    CHECK(world_mujoco_on(&f->c) == ONK_OK);

    char err[1000];
    mjModel *m = mj_loadXML(SCENE, NULL, err, sizeof err);
    CHECK(m != NULL);
    if (!m) { printf("%s\n", err); free(f); return; }
    mjData *d = mj_makeData(m);
    int ql[3], qr[3], vl[3], vr[3];
    const char *names[3] = {"yaw", "shoulder", "elbow"};
    for (int j = 0; j < 3; j++) {
        char buf[32];
        snprintf(buf, sizeof buf, "left_%s", names[j]);
        int id = mj_name2id(m, mjOBJ_JOINT, buf);
        CHECK(id >= 0);
        ql[j] = m->jnt_qposadr[id];
        vl[j] = m->jnt_dofadr[id];
        snprintf(buf, sizeof buf, "right_%s", names[j]);
        id = mj_name2id(m, mjOBJ_JOINT, buf);
        CHECK(id >= 0);
        qr[j] = m->jnt_qposadr[id];
        vr[j] = m->jnt_dofadr[id];
    }
    double *tl = P(f, world_mujoco_PORT_tau_left), *tr = P(f, world_mujoco_PORT_tau_right);
    double *q_l = P(f, world_mujoco_PORT_q_left), *q_r = P(f, world_mujoco_PORT_q_right);
    double *qd_l = P(f, world_mujoco_PORT_qd_left), *qd_r = P(f, world_mujoco_PORT_qd_right);
    for (int j = 0; j < 3; j++) { NEAR(q_l[j], 0, 0); NEAR(q_r[j], 0, 0); }
    /* left: 2, -50 (clamped to ctrlrange 30), 5; right: -1, 10, -100 (clamped to 15) */
    tl[0] = 2; tl[1] = -50; tl[2] = 5;
    tr[0] = -1; tr[1] = 10; tr[2] = -100;
    for (int k = 0; k < 50; k++) { /* 0.1 s: well inside the joint limits */
        CHECK(world_mujoco_cycle(&f->c) == ONK_OK);
        d->ctrl[0] = 2; d->ctrl[1] = -30; d->ctrl[2] = 5;
        d->ctrl[3] = -1; d->ctrl[4] = 10; d->ctrl[5] = -15;
        mj_step(m, d);
    }
    for (int j = 0; j < 3; j++) {
        NEAR(q_l[j], d->qpos[ql[j]], 1e-12);
        NEAR(q_r[j], d->qpos[qr[j]], 1e-12);
        NEAR(qd_l[j], d->qvel[vl[j]], 1e-12);
        NEAR(qd_r[j], d->qvel[vr[j]], 1e-12);
    }
    CHECK(fabs(q_l[1]) > 0.05 && fabs(q_r[2]) > 0.05); /* both moved */
    printf("  after 0.1 s: left q = %.4f %.4f %.4f, right q = %.4f %.4f %.4f\n", q_l[0], q_l[1], q_l[2], q_r[0],
           q_r[1], q_r[2]);

    /* Reconfiguration: both arms held where they were, locally stable. */
    double hl[3], hr[3];
    for (int j = 0; j < 3; j++) { hl[j] = q_l[j]; hr[j] = q_r[j]; }
    fake_set_reconfiguring(1);
    tl[1] = 30; tr[1] = -30; /* ignored */
    double late = 0;
    for (int k = 0; k < 1000; k++) {
        CHECK(world_mujoco_cycle(&f->c) == ONK_OK);
        if (k >= 500)
            for (int j = 0; j < 3; j++) late = fmax(late, fmax(fabs(q_l[j] - hl[j]), fabs(q_r[j] - hr[j])));
    }
    double v = 0;
    for (int j = 0; j < 3; j++) v = fmax(v, fmax(fabs(qd_l[j]), fabs(qd_r[j])));
    printf("  2 s hold: deviation in the second second %.2e rad, final |qd| %.2e rad/s\n", late, v);
    CHECK(late < 5e-3);
    CHECK(v < 1e-3);
    fake_set_reconfiguring(0);

    /* A NaN torque for the right arm: error naming the joint, the right arm held,
     * the left arm still driven. */
    CHECK(world_mujoco_cycle(&f->c) == ONK_OK);
    for (int j = 0; j < 3; j++) hr[j] = q_r[j];
    double v_before = qd_l[1];
    tl[0] = tl[1] = tl[2] = 0;
    tl[1] = 30;
    tr[1] = NAN;
    CHECK(world_mujoco_cycle(&f->c) == ONK_ERR);
    printf("  NaN tau_right -> \"%s\"\n", f->c.errmsg);
    CHECK_STR(f->c.errmsg, "tau_right[1] (joint right_shoulder) is not finite");
    CHECK(one_line(f->c.errmsg));
    CHECK(qd_l[1] > v_before); /* +30 N*m applied to the left shoulder */
    for (int j = 0; j < 3; j++) CHECK(isfinite(q_r[j]) && fabs(q_r[j] - hr[j]) < 1e-2);
    CHECK(world_mujoco_error(&f->c) == ONK_ERR);
    CHECK(world_mujoco_clear(&f->c) == ONK_OK);
    tr[1] = 0;
    tl[2] = -INFINITY;
    CHECK(world_mujoco_cycle(&f->c) == ONK_ERR);
    CHECK_STR(f->c.errmsg, "tau_left[2] (joint left_elbow)");
    tl[2] = 0;
    CHECK(world_mujoco_cycle(&f->c) == ONK_OK);
    CHECK(world_mujoco_off(&f->c) == ONK_OK);
    CHECK(world_mujoco_kill(&f->c) == ONK_OK);
    CHECK(f->c.state == NULL);
    CHECK(world_mujoco_kill(&f->c) == ONK_OK);
    mj_deleteData(d);
    mj_deleteModel(m);
    free(f);
}

/* The small world: prefixes select joints in model order (hinge and slide only),
 * a motor (gear, ctrlrange) or qfrc_applied, passive joints stay still. */
static void test_prefixes_and_forces(void)
{
    fake *f = make("world.xml", 0.002, CAP);
    CHECK(world_mujoco_init(&f->c) == ONK_OK);
    CHECK(I32(f, world_mujoco_PORT_NDOF_left)[0] == 2); /* left_slide, left_hinge2; not left_ball */
    CHECK(I32(f, world_mujoco_PORT_NDOF_right)[0] == 1);
    NEAR(P(f, world_mujoco_PORT_q_min_left)[0], -0.5, 0);
    NEAR(P(f, world_mujoco_PORT_q_max_left)[1], 1, 0);
    NEAR(P(f, world_mujoco_PORT_q_min_right)[0], -1e3, 0); /* unlimited */
    NEAR(P(f, world_mujoco_PORT_q_max_right)[0], 1e3, 0);
    resolve(f);
    CHECK(world_mujoco_on(&f->c) == ONK_OK);
    double *tl = P(f, world_mujoco_PORT_tau_left), *tr = P(f, world_mujoco_PORT_tau_right);
    double *qd_l = P(f, world_mujoco_PORT_qd_left), *qd_r = P(f, world_mujoco_PORT_qd_right);
    double *q_l = P(f, world_mujoco_PORT_q_left);
    /* left slide: 0.4 N -> ctrl 0.2 on gear 2, 2 kg: 0.2 m/s^2 over two 1 ms steps;
     * left hinge: 0.004 N*m on I = 2/5 * 1 kg * 0.01 m^2 = 0.004: 1 rad/s^2 (no actuator);
     * right slide: 1 N on 4 kg (no actuator): 0.25 m/s^2 */
    tl[0] = 0.4; tl[1] = 0.004; tr[0] = 1;
    CHECK(world_mujoco_cycle(&f->c) == ONK_OK);
    NEAR(qd_l[0], 0.2 * 0.002, 1e-12);
    NEAR(q_l[0], 0.2 * 1e-6 * 3, 1e-12);
    NEAR(qd_l[1], 1.0 * 0.002, 1e-9);
    NEAR(qd_r[0], 0.25 * 0.002, 1e-12);
    /* 10 N asked of the left slide: ctrl clamped to 0.25 = 0.5 N; 0.25 m/s^2 */
    tl[0] = 10; tl[1] = 0; tr[0] = 0;
    CHECK(world_mujoco_cycle(&f->c) == ONK_OK);
    NEAR(qd_l[0], 0.2 * 0.002 + 0.25 * 0.002, 1e-12);
    NEAR(qd_l[1], 0.002, 1e-9);
    NEAR(qd_r[0], 0.0005, 1e-12); /* the applied force is replaced, not accumulated */
    CHECK(world_mujoco_kill(&f->c) == ONK_OK);
    free(f);

    /* swapped prefixes: the "left" arm is the right_ joints */
    f = make("world.xml", 0.002, CAP);
    f->mstr[world_mujoco_MOD_left_prefix] = "right_";
    f->mstr[world_mujoco_MOD_right_prefix] = "left_";
    CHECK(world_mujoco_init(&f->c) == ONK_OK);
    CHECK(I32(f, world_mujoco_PORT_NDOF_left)[0] == 1);
    CHECK(I32(f, world_mujoco_PORT_NDOF_right)[0] == 2);
    NEAR(P(f, world_mujoco_PORT_q_min_right)[0], -0.5, 0);
    resolve(f);
    P(f, world_mujoco_PORT_tau_left)[0] = 1; /* right_slide, 4 kg */
    CHECK(world_mujoco_cycle(&f->c) == ONK_OK);
    NEAR(P(f, world_mujoco_PORT_qd_left)[0], 0.0005, 1e-12);
    NEAR(P(f, world_mujoco_PORT_qd_right)[0], 0, 0);
    CHECK(world_mujoco_kill(&f->c) == ONK_OK);
    free(f);

    /* a longer prefix picks a subset; the other arm's prefix may be any disjoint one */
    f = make("world.xml", 0.002, CAP);
    f->mstr[world_mujoco_MOD_left_prefix] = "left_h";
    f->mstr[world_mujoco_MOD_right_prefix] = "oth";
    CHECK(world_mujoco_init(&f->c) == ONK_OK);
    CHECK(I32(f, world_mujoco_PORT_NDOF_left)[0] == 1);
    CHECK(I32(f, world_mujoco_PORT_NDOF_right)[0] == 1);
    NEAR(P(f, world_mujoco_PORT_q_max_left)[0], 1, 0);  /* left_hinge2 */
    NEAR(P(f, world_mujoco_PORT_q_max_right)[0], 1e3, 0); /* other: driven by its motor, gear 1 */
    resolve(f);
    P(f, world_mujoco_PORT_tau_right)[0] = 1; /* 1 kg */
    CHECK(world_mujoco_cycle(&f->c) == ONK_OK);
    NEAR(P(f, world_mujoco_PORT_qd_right)[0], 0.002, 1e-12);
    CHECK(world_mujoco_kill(&f->c) == ONK_OK);
    free(f);
}

int main(void)
{
    write_models();
    test_init_failures();
    test_scene();
    test_prefixes_and_forces();
    return fake_report();
}
