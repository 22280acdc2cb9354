/*
 * min_image.c - the smallest application of lib/ that tests/bench/target/run links for the
 * footprint table: a vector table, a reset handler that copies .data and clears .bss, and a
 * main that initialises one tire (the built-in VI-3 set) and evaluates it forever.
 * MIN_IMAGE_ANALYTIC defined: model 0 alone (sat_analytic_init, sat_analytic_eval); else
 * every model of the set through sat_tire_init and sat_tire_eval (no measured table).
 */
#include <stddef.h>
#include <stdint.h>

#include "sat/sat.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
void Reset_Handler(void);
int main(void);

/* the slip the application reads and the torque it writes (stand-ins for its I/O) */
volatile int32_t min_image_slip_mdeg;
volatile int32_t min_image_torque_mNm;

__attribute__((section(".isr_vector"), used)) static void (*const vectors[2])(void) = {
    (void (*)(void))(uintptr_t)&_estack, Reset_Handler};

void Reset_Handler(void)
{
    const uint32_t *src = &_sidata;
    for (uint32_t *dst = &_sdata; dst < &_edata; dst++) {
        *dst = *src;
        src++;
    }
    for (uint32_t *dst = &_sbss; dst < &_ebss; dst++) {
        *dst = 0u;
    }
    (void)main();
    for (;;) {
    }
}

int main(void)
{
#ifdef MIN_IMAGE_ANALYTIC
    static sat_analytic_t m;
    if (sat_analytic_init(&m, &sat_builtin_params[SAT_BUILTIN_VI3]) != SAT_OK) {
        return 1;
    }
    for (;;) {
        min_image_torque_mNm = sat_analytic_eval(&m, min_image_slip_mdeg).torque_mNm;
    }
#else
    static sat_tire_t t;
    if (sat_tire_init(&t, &sat_builtin_params[SAT_BUILTIN_VI3], NULL) != SAT_OK) {
        return 1;
    }
    for (;;) {
        sat_torque_t out;
        (void)sat_tire_eval(&t, SAT_MODEL_ANALYTIC, min_image_slip_mdeg, &out);
        min_image_torque_mNm = out.torque_mNm;
    }
#endif
}
