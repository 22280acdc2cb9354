/*
 * bench_target.c - the harness that tests/bench/target/run compiles for each Cortex-M core
 * together with lib/, the firmware core and the fake port. The script loads the image into
 * an emulator, calls bench_setup() once and then one bench_* entry point per measurement;
 * it counts the instructions of the measured function itself (from its first instruction to
 * its return), not those of these wrappers. Nothing here runs on the host.
 *
 * The float and double formulas are (13)-(14) as in tests/bench/bench_eval.c: the same
 * constants, the reciprocals precomputed, so that none of the three variants divides per
 * call; the script writes the constants into bench_mf and bench_md (so that the harness does
 * no floating point of its own). The wrappers convert the slip before the call, outside the
 * measured function.
 */
#include <stddef.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "eps/eps_codec.h"
#include "eps/eps_e2e.h"
#include "eps/eps_loop.h"
#include "eps_port_fake.h"
#include "sat/sat.h"
#include "sat/sat_grip.h"

typedef struct {
    float theta_a, theta_b, mtmax, inv_a2, inv_b2;
} bench_model_float_t;

typedef struct {
    double theta_a, theta_b, mtmax, inv_a2, inv_b2;
} bench_model_double_t;

/* the state the script reads or that the entry points use (not static: the script finds them
 * by name) */
sat_analytic_t bench_analytic_model;
sat_tire_t bench_tire;
bench_model_float_t bench_mf;
bench_model_double_t bench_md;
eps_fake_port_t bench_fake;
eps_port_t bench_port;
eps_loop_t bench_loop;
volatile int32_t bench_sink;
volatile float bench_sink_f;
volatile double bench_sink_d;
volatile uint32_t bench_tx_frames;
volatile uint32_t bench_tx_status; /* of them SAT_STATUS */
static uint8_t bench_counter;
static uint8_t bench_param_counter;
/* the grip estimator: the set, the vehicle and each sample are written by the script (a
 * manoeuvre of the plant, sat_tools.plant); bench_grip alone, bench_loop_grip the loop's */
sat_params_t bench_grip_tire;
sat_grip_config_t bench_grip_cfg;
sat_grip_input_t bench_grip_in;
sat_grip_t bench_grip;
sat_grip_t bench_loop_grip;
static uint8_t bench_dyn_counter;
static uint8_t bench_steer_counter;
static uint8_t bench_sample_tag;

/* the measured functions of the float and double variants: the formula alone (slip in deg,
 * torque in N·m), and as a drop-in for sat_analytic_eval (int32 mdeg in, the torque rounded
 * to the nearest mN·m out, half away from zero) */
__attribute__((noinline)) float bench_formula_float(const bench_model_float_t *m, float slip);
__attribute__((noinline)) double bench_formula_double(const bench_model_double_t *m, double slip);
__attribute__((noinline)) int32_t bench_float_mNm(const bench_model_float_t *m, int32_t slip_mdeg);
__attribute__((noinline)) int32_t bench_double_mNm(const bench_model_double_t *m,
                                                   int32_t slip_mdeg);
int32_t bench_setup(void);
void bench_analytic(int32_t slip_mdeg);
void bench_tire_eval(int32_t model, int32_t slip_mdeg);
void bench_lut_eval(int32_t model, int32_t slip_mdeg);
void bench_float(int32_t slip_mdeg);
void bench_double(int32_t slip_mdeg);
void bench_float_drop_in(int32_t slip_mdeg);
void bench_double_drop_in(int32_t slip_mdeg);
void bench_tick(int32_t slip_mdeg, int32_t with_cmd, int32_t set);
void bench_push_cmds(int32_t n, int32_t model, int32_t set_even, int32_t set_odd);
void bench_push_param(int32_t slot, int32_t op, int32_t param_id, int32_t value);
int32_t bench_attach(int32_t slot);
int32_t bench_setup_background(void);
uint32_t bench_background(void);
void bench_step(int32_t advance_us);
int32_t bench_grip_setup(void);
void bench_grip_update(void);
void bench_grip_push(void);
void bench_grip_tick(void);
uint32_t bench_info(int32_t what);
void Reset_Handler(void);

static inline float formula_float(const bench_model_float_t *m, float slip)
{
    const float d = (slip < 0.0f) ? -slip : slip;
    float t;
    if (d > m->theta_b) {
        t = 0.0f;
    } else if (d <= m->theta_a) {
        const float e = m->theta_a - d;
        t = m->mtmax * (1.0f - e * e * m->inv_a2);
    } else {
        const float e = d - m->theta_a;
        t = m->mtmax * (1.0f - e * e * m->inv_b2);
    }
    return (slip < 0.0f) ? -t : t;
}

static inline double formula_double(const bench_model_double_t *m, double slip)
{
    const double d = (slip < 0.0) ? -slip : slip;
    double t;
    if (d > m->theta_b) {
        t = 0.0;
    } else if (d <= m->theta_a) {
        const double e = m->theta_a - d;
        t = m->mtmax * (1.0 - e * e * m->inv_a2);
    } else {
        const double e = d - m->theta_a;
        t = m->mtmax * (1.0 - e * e * m->inv_b2);
    }
    return (slip < 0.0) ? -t : t;
}

float bench_formula_float(const bench_model_float_t *m, float slip)
{
    return formula_float(m, slip);
}

double bench_formula_double(const bench_model_double_t *m, double slip)
{
    return formula_double(m, slip);
}

int32_t bench_float_mNm(const bench_model_float_t *m, int32_t slip_mdeg)
{
    const float t = formula_float(m, (float)slip_mdeg * 1e-3f) * 1000.0f;
    return (int32_t)((t < 0.0f) ? (t - 0.5f) : (t + 0.5f));
}

int32_t bench_double_mNm(const bench_model_double_t *m, int32_t slip_mdeg)
{
    const double t = formula_double(m, (double)slip_mdeg * 1e-3) * 1000.0;
    return (int32_t)((t < 0.0) ? (t - 0.5) : (t + 0.5));
}

/* The loop from its start on the fake port, at the defaults but background activation (on
 * when background is true); 0 when eps_loop_init accepts it, else 2. */
static int32_t start_loop(bool background)
{
    eps_fake_init(&bench_fake, &bench_port);
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    cfg.background_activation = background;
    return (eps_loop_init(&bench_loop, &cfg, &bench_port) == EPS_OK) ? 0 : 2;
}

int32_t bench_setup(void)
{
    const sat_params_t *p = &sat_builtin_params[SAT_BUILTIN_VI3];
    if ((sat_analytic_init(&bench_analytic_model, p) != SAT_OK) ||
        (sat_tire_init(&bench_tire, p, &sat_lut_measured_example) != SAT_OK)) {
        return 1;
    }
    return start_loop(false);
}

/* The loop again from its start, with background activation (eps_loop_background); 0 when
 * eps_loop_init accepts it. */
int32_t bench_setup_background(void)
{
    return start_loop(true);
}

/* The background loop's step: eps_loop_background()'s result (1: it built a set). */
uint32_t bench_background(void)
{
    return eps_loop_background(&bench_loop);
}

void bench_analytic(int32_t slip_mdeg)
{
    const sat_torque_t t = sat_analytic_eval(&bench_analytic_model, slip_mdeg);
    bench_sink = t.torque_mNm + (int32_t)t.flags + (int32_t)t.rounded_away;
}

void bench_tire_eval(int32_t model, int32_t slip_mdeg)
{
    sat_torque_t t;
    const sat_status_t st = sat_tire_eval(&bench_tire, model, slip_mdeg, &t);
    bench_sink = t.torque_mNm + (int32_t)t.flags + (int32_t)st;
}

void bench_lut_eval(int32_t model, int32_t slip_mdeg)
{
    const sat_lut_model_t *lm = (model == 1)   ? &bench_tire.parabola
                                : (model == 2) ? &bench_tire.smiley_horne
                                               : &bench_tire.measured;
    const sat_torque_t t = sat_lut_model_eval(lm, slip_mdeg);
    bench_sink = t.torque_mNm + (int32_t)t.flags + (int32_t)t.rounded_away;
}

void bench_float(int32_t slip_mdeg)
{
    bench_sink_f = bench_formula_float(&bench_mf, (float)slip_mdeg * 1e-3f);
}

void bench_double(int32_t slip_mdeg)
{
    bench_sink_d = bench_formula_double(&bench_md, (double)slip_mdeg * 1e-3);
}

void bench_float_drop_in(int32_t slip_mdeg)
{
    bench_sink = bench_float_mNm(&bench_mf, slip_mdeg);
}

void bench_double_drop_in(int32_t slip_mdeg)
{
    bench_sink = bench_double_mNm(&bench_md, slip_mdeg);
}

/* Queues one SAT_SLIP_CMD: slip on the left wheel, its negative on the right. */
static void push_cmd(int32_t model, int32_t set, int32_t slip_mdeg)
{
    eps_slip_cmd_t c;
    (void)memset(&c, 0, sizeof c);
    c.counter = bench_counter;
    bench_counter = eps_e2e_next_counter(bench_counter);
    c.model = (uint8_t)model;
    c.slip_fl_mdeg = (int16_t)slip_mdeg;
    c.slip_fr_mdeg = (int16_t)-slip_mdeg;
    c.param_set = (uint8_t)set;
    c.seq = bench_counter;
    uint8_t data[8];
    eps_pack_slip_cmd(&c, data);
    eps_e2e_p01_protect(data, (uint16_t)EPS_ID_SLIP_CMD);
    (void)eps_fake_push8(&bench_fake, EPS_ID_SLIP_CMD, data);
}

/* One period: with_cmd != 0 queues one SAT_SLIP_CMD (model 0, parameter set set, slip on the
 * left wheel, its negative on the right) first; the clock advances by the default period. */
void bench_tick(int32_t slip_mdeg, int32_t with_cmd, int32_t set)
{
    if (with_cmd != 0) {
        push_cmd(0, set, slip_mdeg);
    }
    bench_step((int32_t)EPS_DEFAULT_PERIOD_US);
}

/* Queues n SAT_SLIP_CMD of one model: frame k (0..n-1) on set set_even or set_odd (k even,
 * odd), slip -14 deg + k * 1.75 deg (beyond theta_B, zone B and zone A of the built-in sets,
 * both signs). */
void bench_push_cmds(int32_t n, int32_t model, int32_t set_even, int32_t set_odd)
{
    for (int32_t k = 0; k < n; k++) {
        push_cmd(model, ((k & 1) == 0) ? set_even : set_odd, -14000 + (k * 1750));
    }
}

/* Queues one SAT_PARAM_WRITE (op: eps_param_write_op_t). */
void bench_push_param(int32_t slot, int32_t op, int32_t param_id, int32_t value)
{
    eps_param_write_t w;
    (void)memset(&w, 0, sizeof w);
    w.counter = bench_param_counter;
    bench_param_counter = eps_e2e_next_counter(bench_param_counter);
    w.param_set = (uint8_t)slot;
    w.param_id = (uint8_t)param_id;
    w.op = (uint8_t)op;
    w.value = value;
    uint8_t data[8];
    eps_pack_param_write(&w, data);
    eps_e2e_p01_protect(data, (uint16_t)EPS_ID_PARAM_WRITE);
    (void)eps_fake_push8(&bench_fake, EPS_ID_PARAM_WRITE, data);
}

/* Attaches lib/'s measured example to slot's model 3 (active from the next tick's end, like a
 * commit: eps_params_attach); 0 when attached. */
int32_t bench_attach(int32_t slot)
{
    return (eps_params_attach(&bench_loop.params, (uint32_t)slot, &sat_lut_measured_example) ==
            EPS_OK)
               ? 0
               : 1;
}

/* One tick with what is queued; the clock advances by advance_us first (0: a stopped clock). */
void bench_step(int32_t advance_us)
{
    bench_fake.now_us += (uint32_t)advance_us;
    eps_fake_clear_tx(&bench_fake);
    eps_loop_tick(&bench_loop);
    bench_tx_frames = bench_fake.tx_count;
    uint32_t status = 0u;
    for (uint32_t i = 0u; i < bench_fake.tx_count; i++) {
        status += (bench_fake.tx[i].id == EPS_ID_STATUS) ? 1u : 0u;
    }
    bench_tx_status = status;
}

/* Starts the estimator alone (bench_grip, sat_grip_init) and the loop's (eps_loop_set_grip)
 * from bench_grip_tire and bench_grip_cfg: 0 when both accept them. */
int32_t bench_grip_setup(void)
{
    if (sat_grip_init(&bench_grip, &bench_grip_tire, &bench_grip_cfg) != SAT_OK) {
        return 1;
    }
    return (eps_loop_set_grip(&bench_loop, &bench_loop_grip, &bench_grip_tire, &bench_grip_cfg) ==
            EPS_OK)
               ? 0
               : 2;
}

/* One sample, bench_grip_in, through the estimator alone; bench_sink: its mu_hat, and the
 * flags and grip used folded in (the cross-core comparison). */
void bench_grip_update(void)
{
    sat_grip_output_t out;
    const sat_status_t st = sat_grip_update(&bench_grip, &bench_grip_in, &out);
    bench_sink = (int32_t)((uint32_t)out.mu_hat_e3 ^ ((uint32_t)out.grip_used_e3 << 11) ^
                           (out.flags << 22) ^ ((uint32_t)st << 28));
}

/* Queues the sample bench_grip_in as a SAT_VEHICLE_DYN and SAT_VEHICLE_STEER pair (the next
 * sample tag, E2E protected): the loop pairs them and answers one SAT_GRIP. */
void bench_grip_push(void)
{
    eps_vehicle_dyn_t d;
    eps_vehicle_steer_t st;
    (void)memset(&d, 0, sizeof d);
    (void)memset(&st, 0, sizeof st);
    d.counter = bench_dyn_counter;
    bench_dyn_counter = eps_e2e_next_counter(bench_dyn_counter);
    st.counter = bench_steer_counter;
    bench_steer_counter = eps_e2e_next_counter(bench_steer_counter);
    d.sample = bench_sample_tag;
    st.sample = bench_sample_tag;
    bench_sample_tag = (uint8_t)((bench_sample_tag + 1u) & 15u);
    d.speed_cmps = (uint16_t)bench_grip_in.speed_cmps;
    d.yaw_rate_cdegps = (int16_t)bench_grip_in.yaw_rate_cdegps;
    d.ay_mmps2 = (int16_t)bench_grip_in.ay_mmps2;
    st.road_wheel_angle_mdeg = (int16_t)bench_grip_in.road_wheel_angle_mdeg;
    st.aligning_torque_dNm = (int16_t)bench_grip_in.aligning_torque_dNm;
    st.ax_mmps2 = (int16_t)bench_grip_in.ax_mmps2;
    uint8_t data[8];
    eps_pack_vehicle_dyn(&d, data);
    eps_e2e_p01_protect(data, (uint16_t)EPS_ID_VEHICLE_DYN);
    (void)eps_fake_push8(&bench_fake, EPS_ID_VEHICLE_DYN, data);
    eps_pack_vehicle_steer(&st, data);
    eps_e2e_p01_protect(data, (uint16_t)EPS_ID_VEHICLE_STEER);
    (void)eps_fake_push8(&bench_fake, EPS_ID_VEHICLE_STEER, data);
}

/* One period with the pair of bench_grip_in queued first. */
void bench_grip_tick(void)
{
    bench_grip_push();
    bench_step((int32_t)EPS_DEFAULT_PERIOD_US);
}

/* What the script checks between ticks: 0 state, 1 activations, 2 tracking, 3 SAT_TORQUE
 * answered, 4 SAT_PARAM_ACK answered, 5 clock_faults, 6 slots waiting for their activation,
 * 7 ticks since the last SAT_STATUS, 8 switch_errors, 10 SAT_GRIP answered, 11 grip restarts,
 * else the clock monitor's N. */
uint32_t bench_info(int32_t what)
{
    const eps_loop_t *l = &bench_loop;
    switch (what) {
    case 0:
        return l->state;
    case 1:
        return l->stats.activations;
    case 2:
        return l->tracking;
    case 3:
        return l->stats.cmds_answered;
    case 4:
        return l->stats.acks_answered;
    case 5:
        return l->stats.clock_faults;
    case 6:
        return l->params.n_waiting;
    case 7:
        return l->ticks_since_status;
    case 8:
        return l->stats.switch_errors;
    case 10:
        return l->stats.grips_answered;
    case 11:
        return l->stats.grip_restarts;
    default:
        return l->cfg.monitor_ticks;
    }
}

/*
 * FNV-1a over every output of lib/'s evaluations for every int16 slip code: the analytic
 * model alone and sat_tire_eval's models 0..3 (status, torque, flags, rounded_away) on one of
 * four sets (the built-in VI-3 and RHS with the measured example attached, the largest valid
 * set and the smallest, as tests/unit/test_sat_analytic.c has them). The script compares the
 * hash between the cores: the integer code paths of the Cortex-M0+ (no 32 x 32 -> 64-bit
 * multiply) against those of the others.
 */
static uint32_t fnv(uint32_t h, uint32_t v)
{
    uint32_t x = h;
    for (uint32_t i = 0u; i < 4u; i++) {
        x = (x ^ ((v >> (8u * i)) & 0xFFu)) * 16777619u;
    }
    return x;
}

uint32_t bench_hash(int32_t set);
uint32_t bench_hash(int32_t set)
{
    static const sat_params_t extra[2] = {{100000000, 44999, 45000, 20000, 0, 15000, 0, 0, 0, 0},
                                          {1, 1, 45000, 5000, 0, 1, 0, 0, 0, 0}};
    const sat_params_t *p = (set < 2) ? &sat_builtin_params[set] : &extra[(set - 2) & 1];
    static sat_tire_t t;
    static sat_analytic_t a;
    uint32_t h = 2166136261u;
    if ((sat_tire_init(&t, p, &sat_lut_measured_example) != SAT_OK) ||
        (sat_analytic_init(&a, p) != SAT_OK)) {
        return 0u;
    }
    for (int32_t slip = -32768; slip <= 32767; slip++) {
        const sat_torque_t x = sat_analytic_eval(&a, slip);
        h = fnv(h, (uint32_t)x.torque_mNm);
        h = fnv(h, (uint32_t)x.flags | ((uint32_t)x.rounded_away << 8));
        for (int32_t model = 0; model < SAT_MODEL_COUNT; model++) {
            sat_torque_t o;
            const sat_status_t st = sat_tire_eval(&t, model, slip, &o);
            h = fnv(h, (uint32_t)st);
            h = fnv(h, (uint32_t)o.torque_mNm);
            h = fnv(h, (uint32_t)o.flags | ((uint32_t)o.rounded_away << 8));
        }
    }
    return h;
}

/* the entry of the image (the emulator calls the functions above directly) */
void Reset_Handler(void)
{
    (void)bench_setup();
    for (;;) {
    }
}
