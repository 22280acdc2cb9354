/*
 * bench_eval - cost of one evaluation of the analytical model (13)-(14): the fixed-point
 * sat_analytic_eval() next to the same formula in double and in float C (with its
 * reciprocals precomputed too, so none of the three divides per call); and of the
 * lookup-table models 1 (parabola), 2 (Smiley-Horne) and 3 (measured example) through
 * sat_lut_model_eval(), each on slips spread over 1.1 times its own validity range.
 *
 *   bench_eval [--variant fixed|double|float|loop|lut1|lut2|lut3] [--iters N]
 *   bench_eval --sizes     table bytes (const arrays, bucket index included, + the sat_lut_t)
 *                          of each LUT model
 * Without --variant it times all and prints ns per eval. run_bench.sh runs it under
 * callgrind for instruction counts. `loop` is the harness alone (inputs, sink), subtracted.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_util.h"

#include "sat/sat.h"
#include "sat/sat_lut.h"

#define N_SLIPS 1024u

typedef struct {
    double theta_a, theta_b, mtmax, inv_a2, inv_b2;
} model_double_t;

typedef struct {
    float theta_a, theta_b, mtmax, inv_a2, inv_b2;
} model_float_t;

static int32_t slips_mdeg[N_SLIPS];
static int32_t slips_lut[3][N_SLIPS]; /* models 1, 2, 3 */
static sat_lut_model_t lut_models[3];
static double slips_deg[N_SLIPS];
static float slips_degf[N_SLIPS];
static volatile int64_t sink;

__attribute__((noinline)) static double eval_double(const model_double_t *m, double slip)
{
    double d = slip < 0.0 ? -slip : slip;
    double t;
    if (d > m->theta_b) {
        t = 0.0;
    } else if (d <= m->theta_a) {
        double e = m->theta_a - d;
        t = m->mtmax * (1.0 - e * e * m->inv_a2);
    } else {
        double e = d - m->theta_a;
        t = m->mtmax * (1.0 - e * e * m->inv_b2);
    }
    return slip < 0.0 ? -t : t;
}

__attribute__((noinline)) static float eval_float(const model_float_t *m, float slip)
{
    float d = slip < 0.0f ? -slip : slip;
    float t;
    if (d > m->theta_b) {
        t = 0.0f;
    } else if (d <= m->theta_a) {
        float e = m->theta_a - d;
        t = m->mtmax * (1.0f - e * e * m->inv_a2);
    } else {
        float e = d - m->theta_a;
        t = m->mtmax * (1.0f - e * e * m->inv_b2);
    }
    return slip < 0.0f ? -t : t;
}

__attribute__((noinline)) static sat_torque_t eval_fixed(const sat_analytic_t *m, int32_t slip)
{
    return sat_analytic_eval(m, slip);
}

__attribute__((noinline)) static sat_torque_t eval_lut(const sat_lut_model_t *m, int32_t slip)
{
    return sat_lut_model_eval(m, slip);
}

__attribute__((noinline)) static void loop_only(uint32_t i)
{
    sink += slips_mdeg[i % N_SLIPS];
}

static void run(const char *variant, uint64_t iters, const sat_analytic_t *mf,
                const model_double_t *md, const model_float_t *mfl)
{
    if (strcmp(variant, "fixed") == 0) {
        for (uint64_t i = 0; i < iters; i++) {
            sink += eval_fixed(mf, slips_mdeg[i % N_SLIPS]).torque_mNm;
        }
    } else if (strcmp(variant, "double") == 0) {
        for (uint64_t i = 0; i < iters; i++) {
            sink += (int64_t)eval_double(md, slips_deg[i % N_SLIPS]);
        }
    } else if (strcmp(variant, "float") == 0) {
        for (uint64_t i = 0; i < iters; i++) {
            sink += (int64_t)eval_float(mfl, slips_degf[i % N_SLIPS]);
        }
    } else if (strncmp(variant, "lut", 3) == 0 && variant[3] >= '1' && variant[3] <= '3') {
        const int k = variant[3] - '1';
        for (uint64_t i = 0; i < iters; i++) {
            sink += eval_lut(&lut_models[k], slips_lut[k][i % N_SLIPS]).torque_mNm;
        }
    } else {
        for (uint64_t i = 0; i < iters; i++) {
            loop_only((uint32_t)i);
        }
    }
}

static unsigned lut_bytes(const sat_lut_t *t)
{
    unsigned n = t->n;
    unsigned arrays = 4u * n + (t->kind == SAT_LUT_NONUNIFORM ? 4u * n + 4u * (n - 1u) : 0u) +
                      (t->bucket != NULL ? (unsigned)t->n_buckets : 0u);
    return arrays + (unsigned)sizeof *t;
}

int main(int argc, char **argv)
{
    const char *variant = NULL;
    uint64_t iters = 20000000u;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--sizes") == 0) {
            const sat_lut_t *t[3] = {&sat_lut_parabola_norm, &sat_lut_smiley_horne_norm,
                                     &sat_lut_measured_example};
            for (int k = 0; k < 3; k++) {
                printf("table_bytes lut%d %u %s %u\n", k + 1, lut_bytes(t[k]),
                       t[k]->kind == SAT_LUT_UNIFORM
                           ? "uniform"
                           : (t[k]->bucket != NULL ? "non-uniform+bucket-index" : "non-uniform"),
                       (unsigned)t[k]->n);
            }
            return 0;
        }
        if (strcmp(argv[i], "--variant") == 0 && i + 1 < argc) {
            variant = argv[++i];
        } else if (strcmp(argv[i], "--iters") == 0 && i + 1 < argc) {
            iters = strtoull(argv[++i], NULL, 10);
        } else {
            fprintf(stderr, "usage: bench_eval [--variant fixed|double|float|loop|lut1|lut2|lut3] "
                            "[--iters N] | --sizes\n");
            return 2;
        }
    }
    const sat_params_t *p = &sat_builtin_params[SAT_BUILTIN_VI3];
    sat_analytic_t mf;
    if (sat_analytic_init(&mf, p) != SAT_OK) {
        return 1;
    }
    model_double_t md;
    md.theta_a = p->theta_a_mdeg * 1e-3;
    md.theta_b = p->theta_b_mdeg * 1e-3;
    md.mtmax = p->k_t_e4 * 1e-4 * p->c_theta_mNm_per_deg * 1e-3 * md.theta_a / 3.0;
    md.inv_a2 = 1.0 / (md.theta_a * md.theta_a);
    md.inv_b2 = 1.0 / ((md.theta_b - md.theta_a) * (md.theta_b - md.theta_a));
    model_float_t mfl = {(float)md.theta_a, (float)md.theta_b, (float)md.mtmax, (float)md.inv_a2,
                         (float)md.inv_b2};
    /* slips spread over -14..14 deg so every branch is taken, in a scrambled order */
    for (uint32_t i = 0; i < N_SLIPS; i++) {
        int32_t s = (int32_t)((i * 2654435761u) % 28001u) - 14000;
        slips_mdeg[i] = s;
        slips_deg[i] = s * 1e-3;
        slips_degf[i] = (float)slips_deg[i];
    }
    if ((sat_parabola_init(&lut_models[0], p) != SAT_OK) ||
        (sat_smiley_horne_init(&lut_models[1], p) != SAT_OK) ||
        (sat_measured_init(&lut_models[2], &sat_lut_measured_example) != SAT_OK)) {
        return 1;
    }
    for (int k = 0; k < 3; k++) { /* over 1.1 times each model's range, same scrambling */
        uint32_t span = lut_models[k].end_mdeg + lut_models[k].end_mdeg / 10u;
        for (uint32_t i = 0; i < N_SLIPS; i++) {
            slips_lut[k][i] = (int32_t)((i * 2654435761u) % (2u * span + 1u)) - (int32_t)span;
        }
    }
    if (variant != NULL) {
        run(variant, iters, &mf, &md, &mfl);
        return 0;
    }
    const char *variants[] = {"loop", "fixed", "double", "float", "lut1", "lut2", "lut3"};
    double ns[7];
    for (int v = 0; v < 7; v++) {
        run(variants[v], iters / 10u, &mf, &md, &mfl); /* warm-up */
        double best = 1e300;
        for (int rep = 0; rep < 5; rep++) {
            double t0 = bench_now_ns();
            run(variants[v], iters, &mf, &md, &mfl);
            double t = (bench_now_ns() - t0) / (double)iters;
            best = t < best ? t : best;
        }
        ns[v] = best;
    }
    for (int v = 1; v < 7; v++) {
        printf("ns_per_eval %s %.2f net %.2f\n", variants[v], ns[v], ns[v] - ns[0]);
    }
    return 0;
}
