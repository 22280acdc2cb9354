/* Unit tests of the codec (eps_protocol.c, generated from the DBC, and eps_codec.c): byte
 * layout of the eight frames (the v1 frames from the tables of docs/protocol.md, the vehicle
 * and grip frames 0x140..0x142 bit by bit from the start bit and length of each signal in
 * firmware/can/sat_ecu.dbc), round trips, masking, the by-identifier entry points, torque
 * rounding and saturation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps/eps_codec.h"
#include "eps_test_util.h"

static void test_slip_cmd_layout(void **state)
{
    (void)state;
    eps_slip_cmd_t m = {0xA5, 5, 2, -1234, 32767, 7, 0xAB};
    uint8_t d[8];
    eps_pack_slip_cmd(&m, d);
    /* -1234 = 0xFB2E little-endian; counter low nibble, model high nibble */
    const uint8_t want[8] = {0xA5, 0x25, 0x2E, 0xFB, 0xFF, 0x7F, 0x07, 0xAB};
    assert_memory_equal(d, want, 8);
    eps_slip_cmd_t back;
    eps_unpack_slip_cmd(d, &back);
    assert_int_equal(back.crc, 0xA5);
    assert_int_equal(back.counter, 5);
    assert_int_equal(back.model, 2);
    assert_int_equal(back.slip_fl_mdeg, -1234);
    assert_int_equal(back.slip_fr_mdeg, 32767);
    assert_int_equal(back.param_set, 7);
    assert_int_equal(back.seq, 0xAB);
    /* the test helper builds the same bytes (its CRC aside) */
    uint8_t h[8];
    make_cmd(h, 5, 2, -1234, 32767, 7, 0xAB);
    assert_memory_equal(&h[1], &want[1], 7);
}

static void test_slip_cmd_masks_nibbles(void **state)
{
    (void)state;
    eps_slip_cmd_t m = {0, 0x1F, 0x13, INT16_MIN, -1, 255, 0};
    uint8_t d[8];
    eps_pack_slip_cmd(&m, d);
    assert_int_equal(d[1], 0x3F);
    assert_int_equal(d[2], 0x00);
    assert_int_equal(d[3], 0x80);
    assert_int_equal(d[4], 0xFF);
    assert_int_equal(d[5], 0xFF);
}

static void test_torque_layout(void **state)
{
    (void)state;
    const struct {
        uint8_t rfl, rfr, deg, res, byte1;
    } bits[] = {{1, 0, 0, 0, 0x1E}, {0, 1, 0, 0, 0x2E}, {0, 0, 1, 0, 0x4E},
                {0, 0, 0, 1, 0x8E}, {1, 1, 1, 1, 0xFE}, {0, 0, 0, 0, 0x0E}};
    for (size_t i = 0; i < sizeof bits / sizeof bits[0]; i++) {
        eps_torque_t m = {0x11,        14,   bits[i].rfl, bits[i].rfr, bits[i].deg,
                          bits[i].res, 4895, -4895,       0x42,        3};
        uint8_t d[8];
        eps_pack_torque(&m, d);
        /* 4895 = 0x131F, -4895 = 0xECE1 */
        const uint8_t want[8] = {0x11, bits[i].byte1, 0x1F, 0x13, 0xE1, 0xEC, 0x42, 0x03};
        assert_memory_equal(d, want, 8);
        eps_torque_t b;
        eps_unpack_torque(d, &b);
        assert_int_equal(b.counter, 14);
        assert_int_equal(b.range_fl, bits[i].rfl);
        assert_int_equal(b.range_fr, bits[i].rfr);
        assert_int_equal(b.degraded, bits[i].deg);
        assert_int_equal(b.reserved, bits[i].res);
        assert_int_equal(b.torque_fl_dNm, 4895);
        assert_int_equal(b.torque_fr_dNm, -4895);
        assert_int_equal(b.seq, 0x42);
        assert_int_equal(b.result, 3);
    }
}

static void test_status_layout(void **state)
{
    (void)state;
    eps_status_t m = {0x77, 9, 2, 0x1234, 255, 17, 3, 1};
    uint8_t d[8];
    eps_pack_status(&m, d);
    const uint8_t want[8] = {0x77, 0x29, 0x34, 0x12, 0xFF, 0x11, 0x03, 0x01};
    assert_memory_equal(d, want, 8);
    eps_status_t b;
    eps_unpack_status(d, &b);
    assert_int_equal(b.counter, 9);
    assert_int_equal(b.state, 2);
    assert_int_equal(b.max_exec_us, 0x1234);
    assert_int_equal(b.overruns, 255);
    assert_int_equal(b.e2e_errors, 17);
    assert_int_equal(b.overload_drops, 3);
    assert_int_equal(b.protocol_version, 1);
}

static void test_param_write_and_ack_layout(void **state)
{
    (void)state;
    eps_param_write_t w = {0x01, 3, 15, 7, 2, -2};
    uint8_t d[8];
    eps_pack_param_write(&w, d);
    const uint8_t want[8] = {0x01, 0xF3, 0x07, 0x02, 0xFE, 0xFF, 0xFF, 0xFF};
    assert_memory_equal(d, want, 8);
    eps_param_write_t wb;
    eps_unpack_param_write(d, &wb);
    assert_int_equal(wb.param_set, 15);
    assert_int_equal(wb.param_id, 7);
    assert_int_equal(wb.op, 2);
    assert_int_equal(wb.value, -2);
    uint8_t h[8];
    make_pw(h, 3, 15, 7, 2, -2);
    assert_memory_equal(&h[1], &want[1], 7);

    eps_param_ack_t a = {0x02, 4, 1, 1, 5, 267000};
    eps_pack_param_ack(&a, d);
    /* 267000 = 0x000412F8 */
    const uint8_t wa[8] = {0x02, 0x14, 0x01, 0x05, 0xF8, 0x12, 0x04, 0x00};
    assert_memory_equal(d, wa, 8);
    eps_param_ack_t ab;
    eps_unpack_param_ack(d, &ab);
    assert_int_equal(ab.counter, 4);
    assert_int_equal(ab.param_set, 1);
    assert_int_equal(ab.param_id, 1);
    assert_int_equal(ab.result, 5);
    assert_int_equal(ab.value, 267000);
    a.value = INT32_MIN;
    eps_pack_param_ack(&a, d);
    eps_unpack_param_ack(d, &ab);
    assert_int_equal(ab.value, INT32_MIN);
    assert_int_equal(le32(&d[4]), INT32_MIN);
}

/* One signal of the DBC: start bit and length (Intel byte order, bit b of the frame is bit
 * b % 8 of byte b / 8), signedness, and its raw range [min|max] / scale, both ends included. */
typedef struct {
    uint32_t start, len;
    int is_signed;
    int64_t min, max;
} dbc_signal_t;

/* SG_ lines of BO_ 320 SAT_VEHICLE_DYN, BO_ 321 SAT_GRIP and BO_ 322 SAT_VEHICLE_STEER, in
 * the DBC's order; counter 0..14 and confidence 0..200 (100 % / 0.5 %) are the generated
 * range macros of the same DBC lines */
static const dbc_signal_t DBC_VEHICLE_DYN[EPS_SIGNALS_VEHICLE_DYN] = {
    {0, 8, 0, 0, 255},                                                   /* crc */
    {8, 4, 0, EPS_VEHICLE_DYN_COUNTER_MIN, EPS_VEHICLE_DYN_COUNTER_MAX}, /* counter */
    {12, 4, 0, 0, 15},                                                   /* sample */
    {16, 16, 0, 0, 65535},      /* speed, 0..655.35 m/s at 0.01 */
    {32, 16, 1, -32768, 32767}, /* yaw_rate, -327.68..327.67 deg/s at 0.01 */
    {48, 16, 1, -32768, 32767}, /* ay, -32.768..32.767 m/s2 at 0.001 */
};
static const dbc_signal_t DBC_GRIP[EPS_SIGNALS_GRIP] = {
    {0, 8, 0, 0, 255},                                            /* crc */
    {8, 4, 0, EPS_GRIP_COUNTER_MIN, EPS_GRIP_COUNTER_MAX},        /* counter */
    {12, 1, 0, 0, 1},                                             /* warning */
    {13, 1, 0, 0, 1},                                             /* past_peak */
    {14, 1, 0, 0, 1},                                             /* no_estimate */
    {15, 1, 0, 0, 1},                                             /* reserved */
    {16, 16, 0, 0, 65535},                                        /* mu_hat, 0..65.535 at 0.001 */
    {32, 16, 0, 0, 65535},                                        /* grip_used, 0..65.535 */
    {48, 8, 0, EPS_GRIP_CONFIDENCE_MIN, EPS_GRIP_CONFIDENCE_MAX}, /* confidence */
    {56, 8, 0, 0, 255},                                           /* sample */
};
static const dbc_signal_t DBC_VEHICLE_STEER[EPS_SIGNALS_VEHICLE_STEER] = {
    {0, 8, 0, 0, 255},                                                       /* crc */
    {8, 4, 0, EPS_VEHICLE_STEER_COUNTER_MIN, EPS_VEHICLE_STEER_COUNTER_MAX}, /* counter */
    {12, 4, 0, 0, 15},                                                       /* sample */
    {16, 16, 1, -32768, 32767}, /* road_wheel_angle, -32.768..32.767 deg at 0.001 */
    {32, 16, 1, -32768, 32767}, /* aligning_torque, -3276.8..3276.7 Nm at 0.1 */
    {48, 16, 1, -32768, 32767}, /* ax, -32.768..32.767 m/s2 at 0.001 */
};

/* The bytes of a frame built bit by bit from the DBC's layout: bit i of each raw value (two's
 * complement, len bits) at frame bit start + i. */
static void dbc_bytes(const dbc_signal_t *sig, uint32_t n, const int64_t *v, uint8_t d[8])
{
    memset(d, 0, 8);
    for (uint32_t k = 0; k < n; k++) {
        const uint64_t raw = (uint64_t)v[k];
        for (uint32_t i = 0; i < sig[k].len; i++) {
            const uint32_t b = sig[k].start + i;
            if (((raw >> i) & 1u) != 0u) {
                d[b / 8u] = (uint8_t)(d[b / 8u] | (1u << (b % 8u)));
            }
        }
    }
}

/* The values of vector j (0..2): signal k at its minimum, middle or maximum by (j + k) % 3,
 * so that every signal takes each of the three and neighbours differ. */
static void dbc_values(const dbc_signal_t *sig, uint32_t n, uint32_t j, int64_t *v)
{
    for (uint32_t k = 0; k < n; k++) {
        const int64_t mid = sig[k].min + (sig[k].max - sig[k].min) / 2;
        const uint32_t w = (j + k) % 3u;
        v[k] = (w == 0u) ? sig[k].min : ((w == 1u) ? mid : sig[k].max);
    }
}

/* The by-identifier entry points agree with the typed codec and the DBC's bytes. */
static void check_by_id(uint32_t id, uint32_t n, const int64_t *v, const uint8_t want[8])
{
    uint8_t e[8];
    int64_t back[EPS_SIGNALS_MAX];
    assert_int_equal(eps_pack_by_id(id, v, e), n);
    assert_memory_equal(e, want, 8);
    assert_int_equal(eps_unpack_by_id(id, want, back), n);
    for (uint32_t k = 0; k < n; k++) {
        assert_int_equal(back[k], v[k]);
    }
}

static void test_vehicle_dyn_layout_and_range(void **state)
{
    (void)state;
    for (uint32_t j = 0; j < 3u; j++) {
        int64_t v[EPS_SIGNALS_VEHICLE_DYN];
        uint8_t want[8], d[8];
        dbc_values(DBC_VEHICLE_DYN, EPS_SIGNALS_VEHICLE_DYN, j, v);
        dbc_bytes(DBC_VEHICLE_DYN, EPS_SIGNALS_VEHICLE_DYN, v, want);
        const eps_vehicle_dyn_t m = {(uint8_t)v[0],  (uint8_t)v[1], (uint8_t)v[2],
                                     (uint16_t)v[3], (int16_t)v[4], (int16_t)v[5]};
        eps_pack_vehicle_dyn(&m, d);
        assert_memory_equal(d, want, 8);
        eps_vehicle_dyn_t b;
        memset(&b, 0xA5, sizeof b);
        eps_unpack_vehicle_dyn(d, &b);
        assert_int_equal(b.crc, v[0]);
        assert_int_equal(b.counter, v[1]);
        assert_int_equal(b.sample, v[2]);
        assert_int_equal(b.speed_cmps, v[3]);
        assert_int_equal(b.yaw_rate_cdegps, v[4]);
        assert_int_equal(b.ay_mmps2, v[5]);
        check_by_id(EPS_ID_VEHICLE_DYN, EPS_SIGNALS_VEHICLE_DYN, v, want);
    }
}

static void test_grip_layout_and_range(void **state)
{
    (void)state;
    for (uint32_t j = 0; j < 3u; j++) {
        int64_t v[EPS_SIGNALS_GRIP];
        uint8_t want[8], d[8];
        dbc_values(DBC_GRIP, EPS_SIGNALS_GRIP, j, v);
        dbc_bytes(DBC_GRIP, EPS_SIGNALS_GRIP, v, want);
        const eps_grip_t m = {(uint8_t)v[0], (uint8_t)v[1], (uint8_t)v[2],  (uint8_t)v[3],
                              (uint8_t)v[4], (uint8_t)v[5], (uint16_t)v[6], (uint16_t)v[7],
                              (uint8_t)v[8], (uint8_t)v[9]};
        eps_pack_grip(&m, d);
        assert_memory_equal(d, want, 8);
        eps_grip_t b;
        memset(&b, 0xA5, sizeof b);
        eps_unpack_grip(d, &b);
        assert_int_equal(b.crc, v[0]);
        assert_int_equal(b.counter, v[1]);
        assert_int_equal(b.warning, v[2]);
        assert_int_equal(b.past_peak, v[3]);
        assert_int_equal(b.no_estimate, v[4]);
        assert_int_equal(b.reserved, v[5]);
        assert_int_equal(b.mu_hat_e3, v[6]);
        assert_int_equal(b.grip_used_e3, v[7]);
        assert_int_equal(b.confidence_half_pct, v[8]);
        assert_int_equal(b.sample, v[9]);
        check_by_id(EPS_ID_GRIP, EPS_SIGNALS_GRIP, v, want);
    }
    /* each flag alone at its own bit (12..15 of the DBC: byte 1, bits 4..7) */
    for (uint32_t f = 0; f < 4u; f++) {
        int64_t v[EPS_SIGNALS_GRIP] = {0};
        uint8_t want[8], d[8];
        v[2u + f] = 1;
        dbc_bytes(DBC_GRIP, EPS_SIGNALS_GRIP, v, want);
        const eps_grip_t m = {
            0, 0, (uint8_t)v[2], (uint8_t)v[3], (uint8_t)v[4], (uint8_t)v[5], 0, 0, 0, 0};
        eps_pack_grip(&m, d);
        assert_memory_equal(d, want, 8);
        assert_int_equal(d[1], 1u << (DBC_GRIP[2u + f].start % 8u));
    }
}

static void test_vehicle_steer_layout_and_range(void **state)
{
    (void)state;
    for (uint32_t j = 0; j < 3u; j++) {
        int64_t v[EPS_SIGNALS_VEHICLE_STEER];
        uint8_t want[8], d[8];
        dbc_values(DBC_VEHICLE_STEER, EPS_SIGNALS_VEHICLE_STEER, j, v);
        dbc_bytes(DBC_VEHICLE_STEER, EPS_SIGNALS_VEHICLE_STEER, v, want);
        const eps_vehicle_steer_t m = {(uint8_t)v[0], (uint8_t)v[1], (uint8_t)v[2],
                                       (int16_t)v[3], (int16_t)v[4], (int16_t)v[5]};
        eps_pack_vehicle_steer(&m, d);
        assert_memory_equal(d, want, 8);
        eps_vehicle_steer_t b;
        memset(&b, 0xA5, sizeof b);
        eps_unpack_vehicle_steer(d, &b);
        assert_int_equal(b.crc, v[0]);
        assert_int_equal(b.counter, v[1]);
        assert_int_equal(b.sample, v[2]);
        assert_int_equal(b.road_wheel_angle_mdeg, v[3]);
        assert_int_equal(b.aligning_torque_dNm, v[4]);
        assert_int_equal(b.ax_mmps2, v[5]);
        check_by_id(EPS_ID_VEHICLE_STEER, EPS_SIGNALS_VEHICLE_STEER, v, want);
    }
}

static void test_round_trip_all_bytes(void **state)
{
    (void)state;
    /* unpack then pack is the identity on every byte pattern of the payload bytes */
    uint32_t r = 1u;
    for (int i = 0; i < 5000; i++) {
        uint8_t d[8], e[8];
        for (int k = 0; k < 8; k++) {
            r = r * 1664525u + 1013904223u;
            d[k] = (uint8_t)(r >> 24);
        }
        eps_slip_cmd_t c;
        eps_unpack_slip_cmd(d, &c);
        eps_pack_slip_cmd(&c, e);
        assert_memory_equal(d, e, 8);
        eps_torque_t t;
        eps_unpack_torque(d, &t);
        eps_pack_torque(&t, e);
        assert_memory_equal(d, e, 8);
        eps_status_t s;
        eps_unpack_status(d, &s);
        eps_pack_status(&s, e);
        assert_memory_equal(d, e, 8);
        eps_param_write_t w;
        eps_unpack_param_write(d, &w);
        eps_pack_param_write(&w, e);
        assert_memory_equal(d, e, 8);
        eps_param_ack_t a;
        eps_unpack_param_ack(d, &a);
        eps_pack_param_ack(&a, e);
        assert_memory_equal(d, e, 8);
        eps_vehicle_dyn_t vd;
        eps_unpack_vehicle_dyn(d, &vd);
        eps_pack_vehicle_dyn(&vd, e);
        assert_memory_equal(d, e, 8);
        eps_grip_t g;
        eps_unpack_grip(d, &g);
        eps_pack_grip(&g, e);
        assert_memory_equal(d, e, 8);
        eps_vehicle_steer_t vs;
        eps_unpack_vehicle_steer(d, &vs);
        eps_pack_vehicle_steer(&vs, e);
        assert_memory_equal(d, e, 8);
    }
}

static void test_by_id_equals_the_typed_codec(void **state)
{
    (void)state;
    static const uint32_t ids[] = {EPS_ID_SLIP_CMD,    EPS_ID_TORQUE,       EPS_ID_STATUS,
                                   EPS_ID_PARAM_WRITE, EPS_ID_PARAM_ACK,    EPS_ID_VEHICLE_DYN,
                                   EPS_ID_GRIP,        EPS_ID_VEHICLE_STEER};
    static const uint32_t counts[] = {EPS_SIGNALS_SLIP_CMD,  EPS_SIGNALS_TORQUE,
                                      EPS_SIGNALS_STATUS,    EPS_SIGNALS_PARAM_WRITE,
                                      EPS_SIGNALS_PARAM_ACK, EPS_SIGNALS_VEHICLE_DYN,
                                      EPS_SIGNALS_GRIP,      EPS_SIGNALS_VEHICLE_STEER};
    uint32_t r = 7u;
    for (int i = 0; i < 2000; i++) {
        uint8_t d[8];
        for (int k = 0; k < 8; k++) {
            r = r * 1664525u + 1013904223u;
            d[k] = (uint8_t)(r >> 24);
        }
        for (size_t f = 0; f < sizeof ids / sizeof ids[0]; f++) {
            int64_t sig[EPS_SIGNALS_MAX];
            uint8_t e[8];
            assert_int_equal(eps_unpack_by_id(ids[f], d, sig), counts[f]);
            assert_int_equal(eps_pack_by_id(ids[f], sig, e), counts[f]);
            assert_memory_equal(d, e, 8);
        }
        /* the signal values are the typed struct's fields, in DBC order */
        eps_slip_cmd_t c;
        int64_t sig[EPS_SIGNALS_MAX];
        eps_unpack_slip_cmd(d, &c);
        (void)eps_unpack_by_id(EPS_ID_SLIP_CMD, d, sig);
        assert_int_equal(sig[0], c.crc);
        assert_int_equal(sig[2], c.model);
        assert_int_equal(sig[3], c.slip_fl_mdeg);
        assert_int_equal(sig[4], c.slip_fr_mdeg);
        assert_int_equal(sig[6], c.seq);
        eps_param_ack_t a;
        eps_unpack_param_ack(d, &a);
        (void)eps_unpack_by_id(EPS_ID_PARAM_ACK, d, sig);
        assert_int_equal(sig[5], a.value);
    }
}

static void test_by_id_masks_and_refuses_unknown_ids(void **state)
{
    (void)state;
    /* every value is masked to its width: counter 0x1F -> 0xF, model -1 -> 0xF, slip 0x18000
     * -> 0x8000 (-32768), value 2^32 + 5 -> 5 */
    const int64_t cmd[EPS_SIGNALS_SLIP_CMD] = {0x1AB, 0x1F, -1, 0x18000, -2, 0x102, 0x3FF};
    uint8_t d[8];
    assert_int_equal(eps_pack_by_id(EPS_ID_SLIP_CMD, cmd, d), EPS_SIGNALS_SLIP_CMD);
    const uint8_t want[8] = {0xAB, 0xFF, 0x00, 0x80, 0xFE, 0xFF, 0x02, 0xFF};
    assert_memory_equal(d, want, 8);
    const int64_t wr[EPS_SIGNALS_PARAM_WRITE] = {0, 0, 0x13, 1, 0, 4294967301LL};
    assert_int_equal(eps_pack_by_id(EPS_ID_PARAM_WRITE, wr, d), EPS_SIGNALS_PARAM_WRITE);
    assert_int_equal(d[1], 0x30);
    assert_int_equal(d[4], 5);
    assert_int_equal(d[7], 0);
    /* an identifier outside the protocol: 0, nothing written */
    uint8_t keep[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    int64_t sig[EPS_SIGNALS_MAX] = {42};
    const uint32_t others[] = {0u, 0x10Fu, 0x113u, 0x11Fu, 0x122u, 0x7F0u, 0xFFFFFFFFu};
    for (size_t i = 0; i < sizeof others / sizeof others[0]; i++) {
        assert_int_equal(eps_pack_by_id(others[i], cmd, keep), 0);
        assert_int_equal(eps_unpack_by_id(others[i], keep, sig), 0);
    }
    const uint8_t same[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    assert_memory_equal(keep, same, 8);
    assert_int_equal(sig[0], 42);
}

static void test_torque_rounding(void **state)
{
    (void)state;
    /* 0.1 N·m = 100 mN·m; half away from zero */
    const struct {
        int32_t mNm;
        int16_t dNm;
    } v[] = {
        {0, 0},
        {1, 0},
        {49, 0},
        {50, 1},
        {51, 1},
        {149, 1},
        {150, 2},
        {-1, 0},
        {-49, 0},
        {-50, -1},
        {-149, -1},
        {-150, -2},
        {489500, 4895},
        {-489500, -4895},
        {367125, 3671},
        {3276749, 32767},
        {3276750, 32767},
        {3276850, 32767},
        {-3276849, -32767},
        {-3276850, -32767},
        {-3276950, -32767},
        {INT32_MAX, 32767},
        {INT32_MIN, -32767},
        {INT32_MIN + 1, -32767},
        {3276650, 32767},
        {3276649, 32766},
        {-3276650, -32767},
        {-3276649, -32766},
        /* -24.0497 N·m truncates to -24049 mN·m: code -240, its nearest (not -241) */
        {-24049, -240},
    };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        assert_int_equal(eps_torque_trunc_mNm_to_dNm(v[i].mNm), v[i].dNm);
    }
    /* odd symmetry (saturation included: +-32767) and monotonicity around every edge */
    const int32_t edges[] = {0, 3276700, 100000000, INT32_MAX - 20000};
    for (size_t e = 0; e < sizeof edges / sizeof edges[0]; e++) {
        for (int32_t t = edges[e] - 10000; t <= edges[e] + 10000; t++) {
            assert_int_equal(eps_torque_trunc_mNm_to_dNm(t), -eps_torque_trunc_mNm_to_dNm(-t));
        }
    }
    int16_t prev = eps_torque_trunc_mNm_to_dNm(-10000);
    for (int32_t t = -10000; t <= 10000; t++) {
        int16_t q = eps_torque_trunc_mNm_to_dNm(t);
        assert_true(q >= prev);
        prev = q;
    }
}

/* SAT_GRIP's confidence: 0.001 to 0.5 % (5 of 0.001), to nearest, 0..1000 clamped */
static void test_confidence_rounding(void **state)
{
    (void)state;
    const struct {
        int32_t e3;
        uint8_t half_pct;
    } v[] = {
        {0, 0},     {2, 0},      {3, 1},      {7, 1},  {8, 2},     {500, 100},     {997, 199},
        {998, 200}, {1000, 200}, {1001, 200}, {-1, 0}, {-1000, 0}, {INT32_MIN, 0}, {INT32_MAX, 200},
    };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        assert_int_equal(eps_confidence_e3_to_half_pct(v[i].e3), v[i].half_pct);
    }
    /* every value of the range and around it: the nearest code, floor(c / 5 + 1 / 2) */
    for (int32_t c = -100; c <= 1100; c++) {
        const int32_t in = (c < 0) ? 0 : ((c > 1000) ? 1000 : c);
        assert_int_equal(eps_confidence_e3_to_half_pct(c), ((2 * in) + 5) / 10);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_slip_cmd_layout),
        cmocka_unit_test(test_slip_cmd_masks_nibbles),
        cmocka_unit_test(test_torque_layout),
        cmocka_unit_test(test_status_layout),
        cmocka_unit_test(test_param_write_and_ack_layout),
        cmocka_unit_test(test_vehicle_dyn_layout_and_range),
        cmocka_unit_test(test_grip_layout_and_range),
        cmocka_unit_test(test_vehicle_steer_layout_and_range),
        cmocka_unit_test(test_round_trip_all_bytes),
        cmocka_unit_test(test_by_id_equals_the_typed_codec),
        cmocka_unit_test(test_by_id_masks_and_refuses_unknown_ids),
        cmocka_unit_test(test_torque_rounding),
        cmocka_unit_test(test_confidence_rounding),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
