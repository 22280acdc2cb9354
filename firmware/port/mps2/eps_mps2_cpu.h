/*
 * eps_mps2_cpu.h - the three instructions the mps2 port needs that C has no words for,
 * implemented in startup_mps2.S: the semihosting call, WFI, and the interrupt mask.
 */
#ifndef EPS_MPS2_CPU_H
#define EPS_MPS2_CPU_H

#include <stdint.h>

/** Semihosting operation op with argument arg (BKPT 0xAB); returns r0 of the host's answer. */
uint32_t eps_mps2_semihost(uint32_t op, const void *arg);

/** Waits for an interrupt (WFI). */
void eps_mps2_wfi(void);

#endif /* EPS_MPS2_CPU_H */
