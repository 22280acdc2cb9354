# Cross toolchain for the Cortex-M presets (cortex-m0plus, cortex-m3, cortex-m4f, cortex-m7):
# arm-none-eabi-gcc with newlib (Debian gcc-arm-none-eabi, libnewlib-arm-none-eabi;
# host_tools/setup --cross installs them). The CPU is chosen by the cache variable
# SAT_ARM_CPU_FLAGS, e.g. "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
# (CMakePresets.json sets it per preset; it is read at the first configure of a build tree).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
find_program(CMAKE_OBJCOPY arm-none-eabi-objcopy)
find_program(CMAKE_SIZE arm-none-eabi-size)

# No OS to link a test program against: the compiler checks build a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
# The try_compile projects read this file again: hand them the CPU.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES SAT_ARM_CPU_FLAGS)

if(NOT SAT_ARM_CPU_FLAGS)
  message(FATAL_ERROR "arm-none-eabi.cmake: set SAT_ARM_CPU_FLAGS (a cortex-* preset does)")
endif()
set(CMAKE_C_FLAGS_INIT "${SAT_ARM_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_ASM_FLAGS_INIT "${SAT_ARM_CPU_FLAGS}")
# newlib-nano for what an image links from the C library (memcpy, memset; setjmp in the
# target tests); unused sections dropped. (The link line has the CPU flags from CMAKE_C_FLAGS:
# they choose newlib's and libgcc's multilib.)
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs -Wl,--gc-sections")

# Headers and libraries come from the cross compiler's own sysroot, programs from the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
