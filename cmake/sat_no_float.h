/*
 * Forced into every lib/ translation unit of the `sat_no_float` check (-include): any use
 * of a floating type or of libm's names in lib/ is then a compile error. The headers lib/
 * may use are included first so their own text is not affected.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#pragma GCC poison float double malloc calloc realloc free
#pragma GCC poison sqrt sqrtf pow powf fabs fabsf floor ceil round lround
