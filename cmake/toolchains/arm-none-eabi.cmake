# Cross toolchain for the Cortex-M presets (cortex-m0plus, cortex-m3, cortex-m4f, cortex-m7)
# and any other Cortex-M: arm-none-eabi-gcc with newlib (Debian gcc-arm-none-eabi,
# libnewlib-arm-none-eabi; host_tools/setup --cross installs them). The CPU is chosen by the
# cache variable SAT_ARM_CPU_FLAGS, required, e.g. "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16
# -mfloat-abi=hard" (CMakePresets.json sets it per preset; it is read at the first configure
# of a build tree). docs/integration.md, "Installing for Cortex-M", has the commands:
#   cmake -S CHECKOUT -B build --toolchain CHECKOUT/cmake/toolchains/arm-none-eabi.cmake \
#         -DSAT_ARM_CPU_FLAGS="-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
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
  # The configure ends here. CMake looks up the generator's build program only after this
  # file, and without one it would add a second, misleading error ("unable to find a build
  # program"): look it up as it would, so that the message below is the only one.
  if(CMAKE_GENERATOR MATCHES "Ninja")
    find_program(CMAKE_MAKE_PROGRAM NAMES ninja-build ninja samu)
  elseif(CMAKE_GENERATOR MATCHES "Makefiles")
    find_program(CMAKE_MAKE_PROGRAM NAMES gmake make smake)
  endif()
  message(FATAL_ERROR "arm-none-eabi.cmake: SAT_ARM_CPU_FLAGS is not set. Give the CPU's "
          "flags, e.g. -DSAT_ARM_CPU_FLAGS=\"-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 "
          "-mfloat-abi=hard\", or use a preset: cmake --preset cortex-m4f (cortex-m0plus, "
          "cortex-m3, cortex-m7). docs/integration.md, \"Installing for Cortex-M\".")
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
