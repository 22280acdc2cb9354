/*
 * sat_torque.h - the result of every model's evaluation: one torque value and its flags, and
 * the torque truncated toward zero for rounding once to a coarser unit.
 *
 * Layering: <stdint.h> only; included by sat/sat_lut.h and sat/sat.h (see lib/src/sat_fixed.h
 * for the whole include graph of lib/).
 */
#ifndef SAT_SAT_TORQUE_H
#define SAT_SAT_TORQUE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SAT_FLAG_OUT_OF_RANGE 0x01u /**< |slip| beyond the model's validity range (clamped) */
#define SAT_FLAG_SATURATED 0x02u /**< the torque rounded to mN·m exceeded INT32_MAX: saturated */
#define SAT_FLAG_INVALID 0x04u   /**< model pointer NULL or not initialised: torque is 0 */

/**
 * One torque value and the flags that qualify it (8 bytes: returned in registers where the
 * ABI allows).
 *
 * rounded_away is there to round once to a coarser unit: with it sat_torque_trunc_mNm()
 * gives the torque truncated toward zero to whole mN·m, and for any unit of k mN·m with k
 * even (the 0.1 N·m of a CAN signal: k = 100) the torque M rounded to the nearest k mN·m,
 * half away from zero, is  sign(M) * floor((|trunc| + k/2) / k)  exactly, because every
 * half-way point of that grid is a whole number of mN·m. Rounding torque_mNm instead would
 * round twice (e.g. M = 24.0497 N·m -> 24050 mN·m -> 240.5 -> 241 instead of 240).
 */
typedef struct {
    int32_t torque_mNm;   /**< self-aligning torque, 0.001 N·m, rounded to nearest (half away
                               from zero), sign of the slip angle */
    uint8_t flags;        /**< SAT_FLAG_* */
    uint8_t rounded_away; /**< 1: |torque_mNm| = floor(|M|) + 1 (the rounding went away from
                               zero); 0: |torque_mNm| = floor(|M|) (see each model for how
                               exact floor(|M|) is); 0 when saturated */
} sat_torque_t;

/**
 * The torque of t truncated toward zero to whole mN·m: torque_mNm moved one mN·m toward 0
 * when rounded_away is set. t must not be NULL.
 */
static inline int32_t sat_torque_trunc_mNm(const sat_torque_t *t)
{
    int32_t v = t->torque_mNm;
    if (t->rounded_away != 0u) {
        if (v < 0) {
            v++;
        } else {
            v--;
        }
    }
    return v;
}

#ifdef __cplusplus
}
#endif

#endif /* SAT_SAT_TORQUE_H */
