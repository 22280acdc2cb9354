/* Negative control of check_symbols.sh's rule for 32-bit Arm: an evaluation (a function that
 * is not one of lib/'s init, validation or estimator functions) that divides 64-bit values,
 * which a Cortex-M compiles to a call of __aeabi_uldivmod. The check must refuse it, naming
 * sat_eval_divides. tests/bench/target/run compiles it for each core and runs the check. */
#include <stdint.h>

uint64_t sat_eval_divides(uint64_t num, uint64_t den);

uint64_t sat_eval_divides(uint64_t num, uint64_t den)
{
    return (den != 0u) ? (num / den) : 0u;
}
