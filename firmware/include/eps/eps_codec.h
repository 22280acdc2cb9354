/*
 * eps_codec.h - the frames of CAN protocol v1 (eps/eps_protocol.h, generated from the DBC
 * firmware/can/sat_ecu.dbc: structs, enums, pack/unpack) and the one conversion the DBC cannot
 * express: a torque in mN·m to the 0.1 N·m code of SAT_TORQUE.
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

#ifdef __cplusplus
}
#endif

#endif /* EPS_CODEC_H */
