/*
 * sat_model.h - the common start of the model inits of lib/ from a parameter set (private).
 *
 * Layering: sits on top of the public API (sat/sat.h, for sat_params_validate()); included by
 * the model sources sat_analytic.c and sat_empirical.c only, never by sat_params.c, whose
 * validation it calls, nor by any header. See lib/src/sat_fixed.h for the whole graph.
 */
#ifndef SAT_MODEL_H
#define SAT_MODEL_H

#include <stddef.h>
#include <string.h>

#include "sat/sat.h"

/*
 * The common start of every model init from a parameter set: NULL check, zero-fill of the
 * model (so that a failed init leaves a model that evaluates to 0 / invalid), whole-set
 * validation. Returns SAT_ERR_NULL (m NULL), or sat_params_validate()'s result.
 */
static inline sat_status_t sat_model_init_begin(void *m, size_t size, const sat_params_t *p)
{
    if (m == NULL) {
        return SAT_ERR_NULL;
    }
    (void)memset(m, 0, size);
    return sat_params_validate(p);
}

#endif /* SAT_MODEL_H */
