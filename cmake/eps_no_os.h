/*
 * Forced into every firmware core translation unit of the `eps_core_no_os` check (-include,
 * firmware/CMakeLists.txt): floating point, allocation, stdio, sockets and the OS clock are
 * then compile errors in the core. The headers the core may use are included first so their own
 * text is unaffected.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#pragma GCC poison float double malloc calloc realloc free
#pragma GCC poison printf fprintf puts socket bind read write send recv ioctl
#pragma GCC poison clock_gettime clock_nanosleep gettimeofday time usleep sleep
