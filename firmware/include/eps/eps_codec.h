/*
 * eps_codec.h - the frames of CAN protocol v1 (eps/eps_protocol.h, generated from the DBC
 * firmware/can/sat_ecu.dbc: structs, enums, pack/unpack) and the conversions the DBC cannot
 * express, its rounding: a torque in mN·m to the 0.1 N·m code of SAT_TORQUE, and the grip
 * estimator's confidence to the 0.5 % code of SAT_GRIP.
 */
#ifndef EPS_CODEC_H
#define EPS_CODEC_H

#include <stdint.h>

#include "eps/eps_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * The SAT_TORQUE code (0.1 N·m) of a torque given truncated toward zero to whole mN·m
 * (sat_torque_trunc_mNm()): sign * floor((|trunc_mNm| + 50) / 100), which is the exact torque
 * rounded once to the nearest 0.1 N·m, half away from zero (every half-way point is a whole
 * mN·m, so the truncated fraction cannot move the result); then saturated symmetrically to
 * -32767 .. 32767 (-3276.7 .. 3276.7 N·m), so that M(-slip) = -M(slip) holds on the bus too.
 * Defined for every int32.
 */
int16_t eps_torque_trunc_mNm_to_dNm(int32_t trunc_mNm);

/**
 * The SAT_GRIP confidence code (0.5 %, 0..200) of the estimator's confidence (0.001,
 * sat_grip_output_t.confidence_e3): the confidence clamped to 0..1000 and rounded to the
 * nearest 0.5 % (5 of 0.001; no value is half-way), floor((2 c + 5) / 10). Defined for every
 * int32; no division (a libgcc call on a core without a divide instruction).
 */
uint8_t eps_confidence_e3_to_half_pct(int32_t confidence_e3);

#ifdef __cplusplus
}
#endif

#endif /* EPS_CODEC_H */
