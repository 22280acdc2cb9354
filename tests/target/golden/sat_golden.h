/*
 * sat_golden.h - the golden vectors of lib/, shared by the host generator (sat_golden_gen.c,
 * compiled by the host compiler from lib/'s sources) and the target check (test_golden.c):
 * which sets, which evaluators, which slips, and how the outputs are hashed. The expected
 * outputs themselves are the generator's (sat_golden_data.h in the build tree).
 *
 * Sets: the built-in sets, then GOLDEN_RANDOM_SETS seeded random valid sets (written into the
 * data header by the generator, so both sides use the same). Evaluators: sat_tire_eval()
 * with models 0..3 (model 3: lib/'s measured example table attached to every set) and
 * sat_analytic_eval(). Slips: two dense grids, hashed per chunk of GOLDEN_CHUNK slips: every
 * int16 code (the protocol's slip range) and every third mdeg over +-98.3 deg (beyond every
 * set's zones and table ranges, 1.2 * 45 deg at most, but for the zero of (5)); and
 * GOLDEN_EDGES edges per set, compared one by one: 0, +-1, the zone
 * boundaries theta_A and theta_B, each table model's range end, each +-1, the int16 and
 * 17-bit ends, powers of two to 2^30, INT32_MIN, INT32_MAX and their neighbours.
 */
#ifndef SAT_GOLDEN_H
#define SAT_GOLDEN_H

#include <stdint.h>

#include "sat/sat.h"
#include "sat/sat_lut.h"

#define GOLDEN_RANDOM_SETS 20
#define GOLDEN_SETS (SAT_BUILTIN_COUNT + GOLDEN_RANDOM_SETS)
#define GOLDEN_EVALS 5 /* 0..3: sat_tire_eval() of that model; 4: sat_analytic_eval() */
#define GOLDEN_EVAL_ANALYTIC 4
#define GOLDEN_GRIDS 2u
#define GOLDEN_GRID_COUNT 65536u /* slips per grid */
#define GOLDEN_CHUNK 4096u
#define GOLDEN_CHUNKS (GOLDEN_GRIDS * GOLDEN_GRID_COUNT / GOLDEN_CHUNK) /* of both grids */
#define GOLDEN_EDGES 74
#define GOLDEN_HASH_START 0xcbf29ce484222325ull /* FNV-1a 64's offset basis and prime */
#define GOLDEN_HASH_PRIME 0x00000100000001b3ull

/* Slip i (0..GOLDEN_GRID_COUNT-1) of a grid: -32768..32767 step 1, -98304..98301 step 3. */
static inline int32_t golden_grid_step(uint32_t grid)
{
    return (grid == 0u) ? 1 : 3;
}

static inline int32_t golden_grid_slip(uint32_t grid, uint32_t i)
{
    return (golden_grid_step(grid) * ((int32_t)i - 32768));
}

/* Slip j of chunk c of all grids (j < GOLDEN_CHUNK). */
static inline int32_t golden_chunk_slip(uint32_t c, uint32_t j)
{
    const uint32_t per_grid = GOLDEN_GRID_COUNT / GOLDEN_CHUNK;
    return golden_grid_slip(c / per_grid, ((c % per_grid) * GOLDEN_CHUNK) + j);
}

/* Every model of one set, and the results of the two inits. */
typedef struct {
    sat_tire_t tire;
    sat_analytic_t analytic;
    int32_t tire_status;
    int32_t analytic_status;
} golden_model_t;

static inline void golden_init(golden_model_t *g, const sat_params_t *p)
{
    g->tire_status = (int32_t)sat_tire_init(&g->tire, p, &sat_lut_measured_example);
    g->analytic_status = (int32_t)sat_analytic_init(&g->analytic, p);
}

/* One output as two words: the torque, and flags | rounded_away << 8 | status << 16 (status:
 * sat_tire_eval's result; 0 for sat_analytic_eval, which has none). */
static inline void golden_eval(const golden_model_t *g, uint32_t e, int32_t slip_mdeg,
                               uint32_t out[2])
{
    sat_torque_t t;
    uint32_t status = 0u;
    if (e == GOLDEN_EVAL_ANALYTIC) {
        t = sat_analytic_eval(&g->analytic, slip_mdeg);
    } else {
        status = (uint32_t)sat_tire_eval(&g->tire, (int32_t)e, slip_mdeg, &t);
    }
    out[0] = (uint32_t)t.torque_mNm;
    out[1] = (uint32_t)t.flags | ((uint32_t)t.rounded_away << 8) | (status << 16);
}

/* h' = (h ^ w) * prime: for a fixed word each step is a bijection of h, and for a fixed h an
 * injection of w, so one changed word of a chunk always changes the chunk's hash. */
static inline uint64_t golden_hash(uint64_t h, uint32_t w)
{
    return (h ^ (uint64_t)w) * GOLDEN_HASH_PRIME;
}

#endif /* SAT_GOLDEN_H */
