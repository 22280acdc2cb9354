/*
 * exit_status.c - the harness's own negative controls: with SAT_TARGET_FAULT an image that
 * reads an address nothing answers at (a bus fault, escalated to HardFault: the port's
 * unexpected-exception exit), else one whose main returns 7. qemu-run must report both
 * statuses as they are, so that a failing test cannot pass.
 */
#include <stdint.h>

#include "eps_port_mps2.h"

int main(void)
{
#if defined(SAT_TARGET_FAULT)
    eps_mps2_puts("exit_status: reading 0xF0000000\n");
    return (int)*(volatile uint32_t *)0xF0000000u;
#else
    eps_mps2_puts("exit_status: returning 7\n");
    return 7;
#endif
}
