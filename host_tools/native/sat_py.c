/*
 * sat_py.c - batch entry points for driving lib/ from Python (ctypes), so that an exhaustive
 * comparison with the double reference costs one call per sweep instead of one per point.
 * Built with lib/'s sources into build/<preset>/host_tools/libsat_py.so; host only.
 */
#include <stdint.h>

#include "sat/sat.h"

int32_t sat_py_analytic_sweep(const sat_params_t *p, int32_t first_mdeg, int32_t count,
                              int32_t *torque_mNm, uint8_t *flags);

/* Evaluates model 0 at first_mdeg, first_mdeg + 1, ... (count points, wrapping as uint32).
 * Returns the sat_status_t of sat_analytic_init(); outputs are written only on SAT_OK. */
int32_t sat_py_analytic_sweep(const sat_params_t *p, int32_t first_mdeg, int32_t count,
                              int32_t *torque_mNm, uint8_t *flags)
{
    sat_analytic_t m;
    sat_status_t st = sat_analytic_init(&m, p);
    if (st != SAT_OK) {
        return (int32_t)st;
    }
    for (int32_t i = 0; i < count; i++) {
        int32_t slip = (int32_t)((uint32_t)first_mdeg + (uint32_t)i);
        sat_torque_t t = sat_analytic_eval(&m, slip);
        torque_mNm[i] = t.torque_mNm;
        flags[i] = t.flags;
    }
    return (int32_t)SAT_OK;
}
