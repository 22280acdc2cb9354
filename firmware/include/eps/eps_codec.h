/*
 * eps_codec.h - the five frames of CAN protocol v1 (firmware/can/sat_ecu.dbc) as C structs,
 * packed into and unpacked from the 8 data bytes. Little-endian, two's complement; fields
 * narrower than their C type are masked to their width when packed.
 *
 * The codec does not compute the CRC: pack writes the struct's crc field into byte 0 as it
 * is (the loop calls eps_e2e_p01_protect() afterwards), unpack reads it back. That keeps the
 * codec byte-equal with cantools for any signal values (tests/python/test_dbc.py).
 */
#ifndef EPS_CODEC_H
#define EPS_CODEC_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define EPS_PROTOCOL_VERSION 1u
#define EPS_FRAME_DLC 8u

/* Identifiers (also the E2E Data IDs) */
#define EPS_ID_SLIP_CMD 0x110u
#define EPS_ID_TORQUE 0x111u
#define EPS_ID_STATUS 0x112u
#define EPS_ID_PARAM_WRITE 0x120u
#define EPS_ID_PARAM_ACK 0x121u

/** SAT_TORQUE.result */
typedef enum {
    EPS_TORQUE_OK = 0,
    EPS_TORQUE_UNKNOWN_MODEL = 1,
    EPS_TORQUE_UNKNOWN_SET = 2,
    EPS_TORQUE_NOT_AVAILABLE = 3
} eps_torque_result_t;

/** SAT_STATUS.state */
typedef enum { EPS_STATE_INIT = 0, EPS_STATE_NORMAL = 1, EPS_STATE_TIMEOUT = 2 } eps_state_t;

/** SAT_PARAM_WRITE.op */
typedef enum {
    EPS_OP_STAGE = 0,
    EPS_OP_READ = 1,
    EPS_OP_COMMIT = 2,
    EPS_OP_DISCARD = 3
} eps_param_op_t;

/** SAT_PARAM_ACK.result */
typedef enum {
    EPS_ACK_OK = 0,
    EPS_ACK_UNKNOWN_PARAM = 1,
    EPS_ACK_OUT_OF_RANGE = 2,
    EPS_ACK_INCONSISTENT = 3,
    EPS_ACK_SET_EMPTY = 4,
    EPS_ACK_UNKNOWN_OP = 5
} eps_ack_result_t;

/** 0x110 SAT_SLIP_CMD, host -> ECU */
typedef struct {
    uint8_t crc;
    uint8_t counter;      /**< 4 bits */
    uint8_t model;        /**< 4 bits, sat_model_id_t */
    int16_t slip_fl_mdeg; /**< 0.001 deg */
    int16_t slip_fr_mdeg; /**< 0.001 deg */
    uint8_t param_set;
    uint8_t seq;
} eps_slip_cmd_t;

/** 0x111 SAT_TORQUE, ECU -> host */
typedef struct {
    uint8_t crc;
    uint8_t counter;       /**< 4 bits */
    uint8_t range_fl;      /**< 1 bit */
    uint8_t range_fr;      /**< 1 bit */
    uint8_t degraded;      /**< 1 bit */
    uint8_t reserved;      /**< 1 bit, 0 when sent by the ECU */
    int16_t torque_fl_dNm; /**< 0.1 N·m */
    int16_t torque_fr_dNm; /**< 0.1 N·m */
    uint8_t seq;
    uint8_t result;        /**< eps_torque_result_t */
} eps_torque_t;

/** 0x112 SAT_STATUS, ECU -> host */
typedef struct {
    uint8_t crc;
    uint8_t counter; /**< 4 bits */
    uint8_t state;   /**< 4 bits, eps_state_t */
    uint16_t max_exec_us;
    uint8_t overruns;
    uint8_t e2e_errors;
    uint8_t overload_drops;
    uint8_t protocol_version;
} eps_status_t;

/** 0x120 SAT_PARAM_WRITE, host -> ECU */
typedef struct {
    uint8_t crc;
    uint8_t counter;   /**< 4 bits */
    uint8_t param_set; /**< 4 bits */
    uint8_t param_id;  /**< sat_param_id_t */
    uint8_t op;        /**< eps_param_op_t */
    int32_t value;     /**< scaled per param_id (sat_params_t units) */
} eps_param_write_t;

/** 0x121 SAT_PARAM_ACK, ECU -> host */
typedef struct {
    uint8_t crc;
    uint8_t counter;   /**< 4 bits */
    uint8_t param_set; /**< 4 bits */
    uint8_t param_id;
    uint8_t result;    /**< eps_ack_result_t */
    int32_t value;
} eps_param_ack_t;

void eps_pack_slip_cmd(const eps_slip_cmd_t *m, uint8_t data[8]);
void eps_unpack_slip_cmd(const uint8_t data[8], eps_slip_cmd_t *m);
void eps_pack_torque(const eps_torque_t *m, uint8_t data[8]);
void eps_unpack_torque(const uint8_t data[8], eps_torque_t *m);
void eps_pack_status(const eps_status_t *m, uint8_t data[8]);
void eps_unpack_status(const uint8_t data[8], eps_status_t *m);
void eps_pack_param_write(const eps_param_write_t *m, uint8_t data[8]);
void eps_unpack_param_write(const uint8_t data[8], eps_param_write_t *m);
void eps_pack_param_ack(const eps_param_ack_t *m, uint8_t data[8]);
void eps_unpack_param_ack(const uint8_t data[8], eps_param_ack_t *m);

/**
 * The SAT_TORQUE code (0.1 N·m) of a torque given truncated toward zero to whole mN·m
 * (sat_torque_trunc_mNm()): sign * floor((|trunc_mNm| + 50) / 100), which is the exact torque
 * rounded once to the nearest 0.1 N·m, half away from zero (every half-way point is a whole
 * mN·m, so the truncated fraction cannot move the result); then saturated symmetrically to
 * -32767 .. 32767 (-3276.7 .. 3276.7 N·m), so that M(-slip) = -M(slip) holds on the bus too.
 * Defined for every int32.
 */
int16_t eps_torque_trunc_mNm_to_dNm(int32_t trunc_mNm);

#ifdef __cplusplus
}
#endif

#endif /* EPS_CODEC_H */
