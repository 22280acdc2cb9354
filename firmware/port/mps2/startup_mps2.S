/*
 * startup_mps2.S - reset and exceptions of the mps2 port (Cortex-M3, M4F, M7; ARMv7-M):
 * the vector table, the reset handler (FPU on where there is one, .data copied from its load
 * address, .bss zeroed, main, then eps_mps2_exit with main's result) and the instructions of
 * eps_mps2_cpu.h. The symbols of the memory map come from mps2.ld.
 */
    .syntax unified
    .thumb

/* --- vector table: at 0, where the core reads the stack pointer and the reset vector ---- */
    .section .isr_vector, "a", %progbits
    .align 2
    .global eps_mps2_vectors
eps_mps2_vectors:
    .word __stack_top               /* initial main stack pointer */
    .word eps_mps2_reset            /* 1 reset */
    .word mps2_unexpected           /* 2 NMI */
    .word mps2_unexpected           /* 3 HardFault */
    .word mps2_unexpected           /* 4 MemManage */
    .word mps2_unexpected           /* 5 BusFault */
    .word mps2_unexpected           /* 6 UsageFault */
    .word 0, 0, 0, 0                /* 7..10 reserved */
    .word mps2_unexpected           /* 11 SVCall */
    .word mps2_unexpected           /* 12 DebugMonitor */
    .word 0                         /* 13 reserved */
    .word mps2_unexpected           /* 14 PendSV */
    .word eps_mps2_systick_isr      /* 15 SysTick: the clock and tick of eps_port_mps2.c */
    .rept 32                        /* 16..47: the boards' external interrupts, all unused */
    .word mps2_unexpected
    .endr

    .text
/* --- reset ---------------------------------------------------------------------------- */
    .thumb_func
    .global eps_mps2_reset
    .type eps_mps2_reset, %function
eps_mps2_reset:
    ldr     r0, =__stack_top
    msr     msp, r0
    ldr     r0, =0xE000ED08         /* VTOR: this table */
    ldr     r1, =eps_mps2_vectors
    str     r1, [r0]
#if defined(__ARM_FP)
    /* CPACR: full access to the FPU (CP10, CP11) before any floating-point instruction */
    ldr     r0, =0xE000ED88
    ldr     r1, [r0]
    orr     r1, r1, #(0xF << 20)
    str     r1, [r0]
    dsb
    isb
#endif
    /* .data: from its load address (after the code) to RAM */
    ldr     r0, =__data_load
    ldr     r1, =__data_start
    ldr     r2, =__data_end
1:  cmp     r1, r2
    bhs     2f
    ldr     r3, [r0], #4
    str     r3, [r1], #4
    b       1b
2:  /* .bss: zero */
    ldr     r1, =__bss_start
    ldr     r2, =__bss_end
    movs    r3, #0
3:  cmp     r1, r2
    bhs     4f
    str     r3, [r1], #4
    b       3b
4:  bl      main
    bl      eps_mps2_exit           /* r0: main's result, the exit status; does not return */
    b       .
    .size eps_mps2_reset, . - eps_mps2_reset

/* --- every other exception: report its number (IPSR) and exit ------------------------- */
    .thumb_func
    .type mps2_unexpected, %function
mps2_unexpected:
    mrs     r0, ipsr
    ldr     r1, =__stack_top        /* a fresh stack: the fault may come from a broken one */
    mov     sp, r1
    b       eps_mps2_fault
    .size mps2_unexpected, . - mps2_unexpected

/* --- eps_mps2_cpu.h ------------------------------------------------------------------- */
    .thumb_func
    .global eps_mps2_semihost
    .type eps_mps2_semihost, %function
eps_mps2_semihost:                  /* r0 = operation, r1 = argument; r0 = result */
    bkpt    0xAB
    bx      lr
    .size eps_mps2_semihost, . - eps_mps2_semihost

    .thumb_func
    .global eps_mps2_wfi
    .type eps_mps2_wfi, %function
eps_mps2_wfi:
    wfi
    bx      lr
    .size eps_mps2_wfi, . - eps_mps2_wfi

    .pool
