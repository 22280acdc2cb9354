/*
 * divides.c - the negative control of check_division.sh: a 64-bit division, which every
 * 32-bit Arm target compiles into a call to libgcc's __aeabi_uldivmod.
 */
#include <stdint.h>

uint64_t target_divides(uint64_t a, uint64_t b);

uint64_t target_divides(uint64_t a, uint64_t b)
{
    return a / b;
}
