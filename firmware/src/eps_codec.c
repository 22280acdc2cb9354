/*
 * eps_codec.c - the torque code of SAT_TORQUE (pack/unpack are generated: eps_protocol.c).
 */
#include "eps/eps_codec.h"

int16_t eps_torque_trunc_mNm_to_dNm(int32_t trunc_mNm)
{
    /* magnitude in uint32 (|INT32_MIN| = 2^31 fits); mag + 50 cannot overflow */
    const uint32_t mag = (trunc_mNm < 0) ? (0u - (uint32_t)trunc_mNm) : (uint32_t)trunc_mNm;
    uint32_t q = (mag + 50u) / 100u;
    q = (q > (uint32_t)INT16_MAX) ? (uint32_t)INT16_MAX : q; /* symmetric: never -32768 */
    return (int16_t)((trunc_mNm < 0) ? -(int32_t)q : (int32_t)q);
}
