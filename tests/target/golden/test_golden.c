/*
 * test_golden.c - lib/ on the target against the host: every output of the golden vectors
 * (sat_golden.h) compared with what lib/ compiled for the host gave (sat_golden_data.h,
 * written by sat_golden_gen): the inits, each edge value by value, the two grids by chunk
 * hash. Prints each difference (the first 20 in full) and exits 1 if there is one.
 */
#include <stdint.h>

#include "eps_port_mps2.h"
#include "sat_golden.h"
#include "sat_golden_data.h"

static const char *const eval_name[GOLDEN_EVALS] = {
    "sat_tire_eval model 0", "sat_tire_eval model 1", "sat_tire_eval model 2",
    "sat_tire_eval model 3", "sat_analytic_eval"};

static golden_model_t model;
static uint32_t mismatches;

static void report(void)
{
    mismatches++;
}

static void check_init(int s)
{
    if ((model.tire_status != golden_init_out[s][0]) ||
        (model.analytic_status != golden_init_out[s][1]) ||
        ((int32_t)model.tire.available != golden_init_out[s][2])) {
        report();
        eps_mps2_printf("MISMATCH set %d init: tire %ld analytic %ld available %u, host %ld %ld "
                        "%ld\n",
                        s, (long)model.tire_status, (long)model.analytic_status,
                        (unsigned)model.tire.available, (long)golden_init_out[s][0],
                        (long)golden_init_out[s][1], (long)golden_init_out[s][2]);
    }
}

static uint32_t check_edges(int s)
{
    uint32_t n = 0;
    for (uint32_t e = 0; e < GOLDEN_EVALS; e++) {
        for (int k = 0; k < GOLDEN_EDGES; k++) {
            const int32_t slip = golden_edge_slip[s][k];
            uint32_t out[2];
            golden_eval(&model, e, slip, out);
            n++;
            if ((out[0] != golden_edge_out[s][e][k][0]) ||
                (out[1] != golden_edge_out[s][e][k][1])) {
                report();
                if (mismatches <= 20u) {
                    eps_mps2_printf("MISMATCH set %d %s edge %d slip %ld: torque %ld flags/status "
                                    "0x%lx, host %ld 0x%lx\n",
                                    s, eval_name[e], k, (long)slip, (long)(int32_t)out[0],
                                    (unsigned long)out[1],
                                    (long)(int32_t)golden_edge_out[s][e][k][0],
                                    (unsigned long)golden_edge_out[s][e][k][1]);
                }
            }
        }
    }
    return n;
}

static uint32_t check_grid(int s)
{
    uint32_t n = 0;
    for (uint32_t e = 0; e < GOLDEN_EVALS; e++) {
        for (uint32_t c = 0; c < GOLDEN_CHUNKS; c++) {
            uint64_t h = GOLDEN_HASH_START;
            for (uint32_t i = 0; i < GOLDEN_CHUNK; i++) {
                uint32_t out[2];
                golden_eval(&model, e, golden_chunk_slip(c, i), out);
                h = golden_hash(golden_hash(h, out[0]), out[1]);
            }
            n += GOLDEN_CHUNK;
            if (h != golden_grid_hash[s][e][c]) {
                report();
                if (mismatches <= 20u) {
                    const int32_t first = golden_chunk_slip(c, 0);
                    const int32_t last = golden_chunk_slip(c, GOLDEN_CHUNK - 1u);
                    eps_mps2_printf("MISMATCH set %d %s chunk %lu (slips %ld..%ld step %ld): hash "
                                    "0x%016llx, host 0x%016llx\n",
                                    s, eval_name[e], (unsigned long)c, (long)first, (long)last,
                                    (long)((last - first) / (int32_t)(GOLDEN_CHUNK - 1u)),
                                    (unsigned long long)h,
                                    (unsigned long long)golden_grid_hash[s][e][c]);
                }
            }
        }
    }
    return n;
}

int main(void)
{
    uint32_t edges = 0;
    uint32_t grid = 0;
    for (int s = 0; s < GOLDEN_SETS; s++) {
        golden_init(&model, &golden_sets[s]);
        check_init(s);
        edges += check_edges(s);
        grid += check_grid(s);
    }
    eps_mps2_printf("golden: %d sets (%d built-in, %d random), %d evaluators: %lu edge outputs "
                    "value by value, %lu grid outputs in %d chunk hashes; %lu mismatches%s\n",
                    GOLDEN_SETS, SAT_BUILTIN_COUNT, GOLDEN_RANDOM_SETS, GOLDEN_EVALS,
                    (unsigned long)edges, (unsigned long)grid,
                    GOLDEN_SETS * GOLDEN_EVALS * (int)GOLDEN_CHUNKS, (unsigned long)mismatches,
                    GOLDEN_CORRUPTED ? " (expected values corrupted on purpose)" : "");
    return (mismatches == 0u) ? 0 : 1;
}
