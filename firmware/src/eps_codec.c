/*
 * eps_codec.c - SAT_TORQUE's torque code, SAT_GRIP's confidence code (packing: eps_protocol.c).
 */
#include "eps/eps_codec.h"

/*
 * floor(x / 100) for every uint32 x, as a multiply: x * M / 2^37 with M = ceil(2^37 / 100) =
 * 1374389535 = (2^37 + 28) / 100. Proof: x * M / 2^37 = x / 100 + 28 x / (100 * 2^37), and
 * the second term is below 2^32 * 28 / (100 * 2^37) = 0.00875, while the fraction of x / 100
 * is at most 0.99, so the floor is that of x / 100. A compiler makes that multiply of / 100
 * only where the core has a 32 x 32 -> 64-bit multiply; the Cortex-M0/M0+ would call libgcc's
 * division (about 90 instructions) instead, so it gets the high word from 16 x 16 -> 32-bit
 * products, the same value (both forms agree with x / 100 for all 2^32 values of x).
 */
static uint32_t div100(uint32_t x)
{
#if defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_8M_BASE__)
    /* no UMULL: the high word of x * M from 16 x 16 -> 32-bit products */
    const uint32_t m0 = 1374389535u & 0xFFFFu;
    const uint32_t m1 = 1374389535u >> 16;
    const uint32_t x0 = x & 0xFFFFu;
    const uint32_t x1 = x >> 16;
    const uint32_t s1 = (x0 * m1) + ((x0 * m0) >> 16); /* < 2^32 - 2^16 */
    const uint32_t s2 = (s1 & 0xFFFFu) + (x1 * m0);    /* < 2^32 */
    const uint32_t hi = (x1 * m1) + (s1 >> 16) + (s2 >> 16);
    return hi >> 5;
#else
    return (uint32_t)(((uint64_t)x * 1374389535u) >> 37);
#endif
}

int16_t eps_torque_trunc_mNm_to_dNm(int32_t trunc_mNm)
{
    /* magnitude in uint32 (|INT32_MIN| = 2^31 fits); mag + 50 cannot overflow */
    const uint32_t mag = (trunc_mNm < 0) ? (0u - (uint32_t)trunc_mNm) : (uint32_t)trunc_mNm;
    uint32_t q = div100(mag + 50u);
    q = (q > (uint32_t)INT16_MAX) ? (uint32_t)INT16_MAX : q; /* symmetric: never -32768 */
    return (int16_t)((trunc_mNm < 0) ? -(int32_t)q : (int32_t)q);
}

uint8_t eps_confidence_e3_to_half_pct(int32_t confidence_e3)
{
    uint32_t c = 0u;
    if (confidence_e3 > 1000) {
        c = 1000u;
    } else if (confidence_e3 > 0) {
        c = (uint32_t)confidence_e3;
    } else {
        /* 0 and below: 0 */
    }
    /* floor((c + 2) / 5) as (c + 2) 52429 / 2^18, 52429 = (2^18 + 1) / 5: the product is
     * (c + 2) / 5 + (c + 2) / (5 2^18), whose second term stays below 1/5 for c + 2 < 2^18,
     * so the floor is that of (c + 2) / 5; (c + 2) 52429 < 2^26 */
    return (uint8_t)(((c + 2u) * 52429u) >> 18);
}
