/*
 * sat_lut.h - 1-D lookup tables in fixed point, and the empirical SAT models built on them:
 * model 1 (2), model 2 (3)-(5) and model 3 (measured bench data).
 *
 * A table (struct sat_lut) is const data written by the generator (`sat-gen tables`,
 * host_tools/sat_tools/lut/build.py) into lib/src/generated/; the C code never builds one.
 *
 * Table coordinate c (uint32), the engine's input:
 *  - SAT_LUT_UNIFORM: breakpoints x_i = i * x_step (i = 0..n-1); c is the position in steps,
 *    Q16.16: i = c >> 16, fraction f = c & 0xFFFF; index by shift, no search.
 *    value = y[i] + round((y[i+1] - y[i]) * f / 2^16)
 *  - SAT_LUT_NONUNIFORM: breakpoints x[0] = 0 < x[1] < ... < x[n-1] = x_end; c is in x units;
 *    i found by the bucket index when the table has one (n <= 256): b = min(c >> bucket_shift,
 *    n_buckets - 1), i = bucket[b], then one compare i += (x[i+1] <= c) (the generator picks
 *    the widest power-of-two bucket holding at most one breakpoint past its start, and
 *    sat_lut_check() verifies it); else by binary search (ceil(log2(n-1)) steps); then
 *    value = y[i] + round((c - x[i]) * slope[i] / 2^slope_shift), slope[i] precomputed by
 *    the generator ((y[i+1] - y[i]) / (x[i+1] - x[i]) * 2^slope_shift), so no division.
 *  - both: c >= the last breakpoint gives y[n-1] (clamp at the end); 64-bit products,
 *    rounding half away from zero, result saturated to int32: defined for every c.
 *
 * Slopes against points: on every segment the value stays within [min(y[i], y[i+1]) - 1,
 * max(y[i], y[i+1]) + 1] (y units: mN·m for a measured table); sat_lut_check() refuses a
 * table whose stored slopes leave that band anywhere, so that no init (sat_measured_init(),
 * sat_lut_model_init(), sat_tire_init()) accepts one. Why this holds exactly with one value
 * per segment, computed at init by the evaluation's own arithmetic:
 *  - uniform: y[i] + round(dy * f / 2^16) with f <= 2^16 - 1 is within [y[i], y[i+1]]
 *    (|dy| f / 2^16 < |dy|, and rounding to an integer keeps it <= |dy|): nothing to check;
 *  - non-uniform: on segment i the coordinates are c = x[i] + dx, dx = 0 .. x[i+1]-x[i]-1;
 *    slope[i] * dx is monotonic in dx, and so are the rounding half away from zero and the
 *    saturation, so the value is monotonic on the segment and its extremes are at dx = 0
 *    (y[i] itself) and at the last coordinate before x[i+1]; the check computes that one
 *    value with the evaluation's code (sat_lut_at()'s) and compares it with the band.
 * The slopes are checked, not recomputed from x and y: a table is const data that the model
 * points to (no copy, no storage for n - 1 slopes, no division at evaluation), and the
 * generator's rounded slopes are the ones every output bit of a valid table depends on.
 * The generator's slope, round((y[i+1] - y[i]) / (x[i+1] - x[i]) * 2^slope_shift), puts the
 * value within dx / 2^(slope_shift + 1) + 1/2 of the chord between the two points, so it
 * passes wherever the segment is at most 2^slope_shift x units wide.
 *
 * Units (the table's quantity field):
 *  - SAT_LUT_QTY_NORMALIZED: x in 2^-x_frac_bits of a dimensionless variable, y Q30
 *    (SAT_LUT_NORM_Y_FRAC_BITS) of a dimensionless value. The two built-in tables:
 *      sat_lut_parabola_norm      (2): y = 2x - x^2, x = delta / delta_Mtmax on [0, 1.2]
 *      sat_lut_smiley_horne_norm  (3)-(5): y = M / (a phi R_N), x = u = k_bo delta / (phi R_N)
 *                                 on [0, 2.925] (2.925 = the zero of (5))
 *    They serve every tire: sat_parabola_init() / sat_smiley_horne_init() scale them to one
 *    parameter set at init (every division there).
 *  - SAT_LUT_QTY_SLIP_TORQUE: x in mdeg of slip (x_frac_bits 0), y in mN·m (measured data,
 *    model 3). Validity range [0, x_end] mdeg; the first value is 0 (odd symmetry).
 *
 * Error bounds (against the double reference, host_tools/sat_tools/model/reference.py; stated and
 * proven by the generator in the header of each generated file, checked exhaustively over
 * every int16 mdeg slip code by tests/python/lut/test_lut_vs_reference.py):
 *  - model 1: |M_lut - M_(2)| <= E1 * M_tmax + 1 mN·m, E1 <= 1e-4;
 *  - model 2: |M_lut - M_(3)-(5)| <= E2 * 0.12 a phi R_N + 1 mN·m, E2 <= 1e-4;
 *  - model 3: |M_lut - M_data| <= E3 + 1 mN·m, M_data the piecewise-linear interpolation of
 *    the CSV points, E3 in the table's header.
 *  The + 1 mN·m covers the rounding of the result to mN·m and of the slip mapping.
 *
 * Attaching measured data to a parameter set (model 3): generate a table from the bench CSV
 * (`sat-gen measured data.csv --name sat_lut_my_tire -o lib/src/generated/...c`), add the .c
 * file to the build, and pass the table to sat_tire_init(&t, &params, &sat_lut_my_tire).
 * The firmware holds one `const sat_lut_t *` per parameter slot (NULL by default: model 3
 * gives SAT_ERR_NOT_AVAILABLE, protocol result 3) and passes it at every init of that slot.
 * lib/ ships one synthetic example, sat_lut_measured_example (VI-3 model 0 plus noise; not
 * bench data), that the Linux simulator can attach to a slot by command-line option.
 *
 * Layering: this header owns the table types (sat_lut_t, sat_lut_model_t, sat_ratio_t) and
 * includes only sat/sat_types.h and sat/sat_torque.h; sat/sat.h includes it, never the other
 * way round (include graph of lib/: lib/src/sat_fixed.h). Including sat/sat.h gives all of it.
 */
#ifndef SAT_SAT_LUT_H
#define SAT_SAT_LUT_H

#include <stdint.h>

#include "sat/sat_torque.h" /* sat_torque_t, SAT_FLAG_* */
#include "sat/sat_types.h"  /* sat_status_t, sat_params_t */

#ifdef __cplusplus
extern "C" {
#endif

#define SAT_LUT_UNIFORM 0u    /**< breakpoints i * x_step: index by shift */
#define SAT_LUT_NONUNIFORM 1u /**< breakpoints x[]: bucket index, else binary search */

#define SAT_LUT_QTY_NORMALIZED 0u  /**< x: 2^-x_frac_bits of a dimensionless variable, y: Q30 */
#define SAT_LUT_QTY_SLIP_TORQUE 1u /**< x: mdeg of slip, y: mN·m (measured, model 3) */

#define SAT_LUT_NORM_Y_FRAC_BITS 30 /**< y of a normalized table is Q30 (1.0 = 2^30) */
#define SAT_LUT_Y_ABS_MAX                                                                          \
    0x40000000L /**< 2^30: |y[i]| limit of every table (headroom for the interpolation) */
#define SAT_LUT_N_MIN 2u
#define SAT_LUT_N_MAX 4096u
/** n limit of a table with a bucket index (uint8_t segments) */
#define SAT_LUT_BUCKET_N_MAX 256u

/** A const 1-D lookup table (struct sat_lut below); also model 3's measured-data table. */
typedef struct sat_lut sat_lut_t;

/** A const 1-D lookup table; fill with designated initializers (the generator does). */
struct sat_lut {
    uint8_t kind;         /**< SAT_LUT_UNIFORM or SAT_LUT_NONUNIFORM */
    uint8_t quantity;     /**< SAT_LUT_QTY_*: what x and y mean */
    uint8_t x_frac_bits;  /**< x unit = 2^-x_frac_bits of the input quantity, 0..31 */
    uint8_t slope_shift;  /**< non-uniform: slope[i] unit = 2^-slope_shift y per x, 1..62 */
    uint16_t n;           /**< breakpoints, SAT_LUT_N_MIN..SAT_LUT_N_MAX */
    uint32_t x_step;      /**< uniform: spacing in x units, >= 1 (0 for non-uniform) */
    uint32_t x_end;       /**< the last breakpoint in x units, (n-1)*x_step when uniform */
    const int32_t *y;     /**< n values, |y| <= 2^30 */
    const uint32_t *x;    /**< non-uniform: n breakpoints; uniform: NULL */
    const int32_t *slope; /**< non-uniform: n-1 segment slopes; uniform: NULL */
    /* optional bucket index of a non-uniform table (NULL: binary search); after the fields
     * above so that older initializers (and mirrors of the struct) stay valid */
    const uint8_t *bucket; /**< n_buckets segment indices: bucket[b] = the segment holding
                                coordinate b << bucket_shift */
    uint16_t n_buckets;    /**< (x[n-2] >> bucket_shift) + 1; 0 without an index */
    uint8_t bucket_shift;  /**< bucket width 2^bucket_shift x units, 0..31 */
};

/**
 * One lookup-table model bound to one tire (models 1..3), written by the init functions
 * below, evaluated by sat_lut_model_eval(). |slip| in mdeg is mapped to the table's
 * coordinate c = floor(|slip| * in_gain / 2^in_shift), the table value y to mN·m by
 * round(|y| * out_gain / 2^out_shift). Every constant is derived at init (all divisions
 * there). The short path of the evaluation (|slip| < fast_end) computes the same two
 * products as high words of 32 x 32 -> 64-bit products, with the shifts split into a shift
 * before the product and one after it: c = hi((|slip| << in_pre) * in_gain) >> in_post and
 * h = hi((|y| << out_pre) * out_gain) >> out_post = floor(|y| * out_gain / 2^(out_shift - 1)).
 * Treat the fields as private; a zero-filled struct evaluates to 0 with SAT_FLAG_INVALID.
 */
typedef struct {
    const sat_lut_t *lut; /**< the const table (normalized or measured); NULL: not initialised */
    uint32_t end_mdeg;    /**< last |slip| inside the validity range (floor of the end) */
    uint32_t c_end;       /**< table coordinate of the end of the validity range */
    uint32_t in_gain;     /**< table coordinate per mdeg, times 2^in_shift */
    uint32_t out_gain;    /**< mN·m per table LSB, times 2^out_shift */
    uint32_t fast_end;    /**< a |slip| below it takes the short path (see sat_lut_model_init) */
    uint8_t in_shift;
    uint8_t out_shift;
    uint8_t in_pre; /**< in_shift = 32 - in_pre + in_post, one of the two 0 */
    uint8_t in_post;
    uint8_t out_pre; /**< out_shift = 33 - out_pre + out_post, one of the two 0 */
    uint8_t out_post;
    uint8_t dx_pre;   /**< non-uniform: 32 - slope_shift, for the short path */
    uint8_t end_last; /**< 1: the short path's value beyond the range, the table's last y */
} sat_lut_model_t;

/**
 * Checks that a table is well formed: kind and quantity known, n in range, uniform:
 * x_step >= 1 and x_end = (n-1) x_step, x and slope NULL; non-uniform: x[0] = 0, x strictly
 * increasing, x[n-1] = x_end, slope not NULL, slope_shift 1..62; |y| <= 2^30;
 * x_frac_bits <= 31; a bucket index (non-uniform only, n <= 256): n_buckets =
 * (x[n-2] >> bucket_shift) + 1, every bucket[b] the segment holding b << bucket_shift, and
 * at most one breakpoint of x[1..n-2] inside each bucket past that segment's start (the
 * last bucket: up to x_end); without one, bucket NULL, n_buckets and bucket_shift 0;
 * non-uniform: the slopes within the points (the value at x[i+1] - 1 of every segment i
 * within [min(y[i], y[i+1]) - 1, max(y[i], y[i+1]) + 1] y units, see the top of this file).
 * Loops over the table (init time only: one 64-bit product per segment for the slopes).
 * @retval SAT_OK, SAT_ERR_NULL (lut or lut->y NULL), SAT_ERR_ARG_RANGE (any other rule,
 *         a slope that contradicts its points included)
 */
sat_status_t sat_lut_check(const sat_lut_t *lut);

/**
 * The table's value at table coordinate c (see the top of this file). lut must have passed
 * sat_lut_check(); NULL gives 0. Every c is defined (clamped to the last breakpoint).
 */
int32_t sat_lut_at(const sat_lut_t *lut, uint32_t c);

/** A rational number num / den (init-time arguments only). */
typedef struct {
    uint64_t num;
    uint64_t den;
} sat_ratio_t;

/**
 * Binds a table to one tire: m then maps |slip| in mdeg to the table coordinate and the
 * table value to mN·m. All divisions happen here.
 * @param x_per_mdeg  the input quantity of the table per mdeg of slip (x = slip * ratio);
 *                    num, den > 0, den < 2^62
 * @param end         end of the validity range in the input quantity (<= the table's end,
 *                    1 x unit of tolerance); num, den > 0, num < 2^31, den < 2^31,
 *                    num * 2^(x_frac_bits + 16) < 2^63
 * @param mNm_per_y   mN·m per unit of the table's output quantity (y = 1.0 for normalized
 *                    tables, 1 mN·m for measured ones); num > 0, 0 < den < 2^32,
 *                    num / den < 2^31 * 2^30 (normalized) or < 2^31 (measured)
 * The products end.num * x_per_mdeg.den and end.den * x_per_mdeg.num must be < 2^64.
 * The mapping's gain in_gain 2^-in_shift is the product of two 32-bit gains, x_per_mdeg and
 * the coordinates per unit of input (2^(x_frac_bits + 16) / x_step for a uniform table,
 * 2^x_frac_bits otherwise), each round(ratio 2^s) with 32 significant bits, rounded once to
 * nearest (ties up) to 32 significant bits (fewer where in_shift would pass 63: a ratio
 * below 2^-32).
 * Mapping error: c is within 2 units of the exact coordinate (floor, and the 32-bit gain).
 * The short path (fast_end > 0) needs: a uniform table with every |y[i+1] - y[i]| < 2^31, or
 * a non-uniform one with a bucket index, slope_shift <= 32 and every segment narrower than
 * 2^slope_shift x units; the largest |y| the interpolation can give, shifted by out_pre,
 * below 2^32 and its torque not saturated. fast_end is then the first |slip| that is beyond
 * the range, maps to c_end or beyond, or (in_shift < 32) reaches 2^in_shift; where such a
 * table's c_end is its last breakpoint, beyond the range is the short path too (end_last).
 * Checked here, with loops over the table (init time only).
 * @retval SAT_OK             m is ready for sat_lut_model_eval()
 * @retval SAT_ERR_NULL       m or lut NULL (m, if not NULL, is zero-filled)
 * @retval SAT_ERR_ARG_RANGE  lut fails sat_lut_check() or a ratio breaks its limits;
 *                            m zero-filled
 */
sat_status_t sat_lut_model_init(sat_lut_model_t *m, const sat_lut_t *lut, sat_ratio_t x_per_mdeg,
                                sat_ratio_t end, sat_ratio_t mNm_per_y);

/**
 * Torque of a lookup-table model at one slip angle, any int32 value.
 * @return torque in mN·m with M(-slip) = -M(slip); |slip| > end_mdeg gives the value at the
 *         end of the range with SAT_FLAG_OUT_OF_RANGE; a value that rounds beyond INT32_MAX
 *         (|V| >= INT32_MAX + 1/2 mN·m, V below) is ±INT32_MAX with SAT_FLAG_SATURATED
 *         (rounded_away 0); m NULL or not initialised: {0, SAT_FLAG_INVALID, 0}.
 *         The table's own value V = y * out_gain / 2^out_shift (y interpolated as above) is
 *         an exact binary fraction: torque_mNm is V rounded to nearest, and
 *         sat_torque_trunc_mNm() V truncated, both exactly, so a code rounded once from the
 *         truncated value (see sat_torque_t)
 *         is the nearest code of the table's own value.
 * No division, no float; one 32 x 32 -> 64-bit multiply for the mapping, one for the
 * interpolation, one for the scaling; the non-uniform search is one bucket load and one
 * compare with a bucket index, else ceil(log2(n-1)) compares. |slip| < fast_end takes the
 * short path, inline here and in sat_tire_eval() (lib/src/sat_model.h); the rest
 * sat_lut_model_eval_long(), the same values.
 */
sat_torque_t sat_lut_model_eval(const sat_lut_model_t *m, int32_t slip_mdeg);

/* ---------------------------------------------------------------------------------------- */
/* The empirical models (lib/src/sat_empirical.c)                                           */

/** The normalized tables of (2) and (3)-(5) (lib/src/generated/sat_lut_tables.c). */
extern const sat_lut_t sat_lut_parabola_norm;
extern const sat_lut_t sat_lut_smiley_horne_norm;

/** The synthetic measured-data example for set 0 (lib/src/generated/sat_lut_measured_example.c). */
extern const sat_lut_t sat_lut_measured_example;

/**
 * Model 1: (2) with M_tmax by (12) and delta_Mtmax = theta_A, validity range [0, 1.2 theta_A]
 * (end_mdeg = floor(1.2 theta_A)); beyond it the value at 1.2 theta_A, 0.96 M_tmax.
 * @retval SAT_OK, SAT_ERR_NULL, the sat_params_validate() error (m zero-filled)
 */
sat_status_t sat_parabola_init(sat_lut_model_t *m, const sat_params_t *p);

/**
 * Model 2: (3)-(5) with k_bo = 2 C_theta / a (10); validity range up to the zero of (5),
 * u = k_bo delta / (phi R_N) = 2.925; beyond it 0.
 * @retval SAT_OK, SAT_ERR_NULL, the sat_params_validate() error,
 *         SAT_ERR_NOT_AVAILABLE (a or R_N is 0); m is zero-filled on every error
 */
sat_status_t sat_smiley_horne_init(sat_lut_model_t *m, const sat_params_t *p);

/**
 * Model 3: a measured table (quantity SAT_LUT_QTY_SLIP_TORQUE, x_frac_bits 0, y[0] = 0,
 * x_end <= INT32_MAX), validity range [0, x_end] mdeg; beyond it the last value. Every
 * sat_lut_check() rule applies, so a non-uniform table whose slopes contradict its points
 * (a torque outside [min - 1, max + 1] mN·m of the two breakpoints around any slip) is
 * refused: an accepted table's torque between two breakpoints lies within that band.
 * @retval SAT_OK, SAT_ERR_NULL (m or table NULL), SAT_ERR_ARG_RANGE (not a well-formed
 *         slip/torque table, slopes included); m zero-filled on every error
 */
sat_status_t sat_measured_init(sat_lut_model_t *m, const sat_lut_t *table);

#ifdef __cplusplus
}
#endif

#endif /* SAT_SAT_LUT_H */
