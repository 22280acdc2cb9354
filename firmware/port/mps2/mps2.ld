/*
 * mps2.ld - memory map of the mps2 port (QEMU's mps2-an385, mps2-an386 and mps2-an500 alike):
 * the image in ZBT SSRAM1 at 0 (the role of flash: code, constants, the initial values of
 * .data), data, stack in ZBT SSRAM2/3 at 0x20000000. No heap: nothing allocates.
 */
MEMORY
{
    CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(eps_mps2_reset)

/* main stack, at the top of what .data and .bss leave */
EPS_MPS2_STACK_SIZE = DEFINED(EPS_MPS2_STACK_SIZE) ? EPS_MPS2_STACK_SIZE : 64K;

SECTIONS
{
    .text :
    {
        KEEP(*(.isr_vector))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > CODE

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE

    .data : ALIGN(4)
    {
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > CODE
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4)
    {
        __bss_start = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM

    .stack (NOLOAD) : ALIGN(8)
    {
        . = . + EPS_MPS2_STACK_SIZE;
        __stack_top = .;
    } > RAM
}
