cmake_minimum_required(VERSION 3.20)
# The version's one source is lib/include/sat/sat.h (SAT_VERSION_MAJOR, _MINOR, _PATCH).
include(${CMAKE_CURRENT_LIST_DIR}/cmake/sat_version.cmake)
sat_read_version(${CMAKE_CURRENT_LIST_DIR}/lib/include/sat/sat.h SAT_VERSION)
project(sat_ecu VERSION ${SAT_VERSION} LANGUAGES C)

# lib/ and the firmware core are C99 on every target; the host builds add tests and tools.
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# SAT_IS_TOP_LEVEL, SAT_WARNINGS_AS_ERRORS, sat_target_warnings()
include(${CMAKE_CURRENT_LIST_DIR}/cmake/sat_warnings.cmake)

# Without a build type a single-configuration generator would compile without -O: the
# checkout's own build is then Release (the presets keep theirs: RelWithDebInfo, Debug).
get_property(_sat_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(SAT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT _sat_multi_config)
  message(STATUS "sat: no CMAKE_BUILD_TYPE given: Release")
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug, Release, RelWithDebInfo or MinSizeRel" FORCE)
endif()

# As part of another project (FetchContent, add_subdirectory) the checkout builds sat::sat and
# sat::eps only: no tests, no checks, no eps-sim, no install rules unless asked. Cross builds
# have no tests by default; the cortex-* presets turn them on (tests/target, the images that
# run under QEMU). SAT_BUILD_TESTS=OFF builds no test executable or image at all.
if(SAT_IS_TOP_LEVEL AND NOT CMAKE_CROSSCOMPILING)
  set(_sat_tests_default ON)
else()
  set(_sat_tests_default OFF)
endif()
option(SAT_BUILD_TESTS
       "Build the tests: on the host the unit tests, the Python bindings and the benchmarks; in a cross build the target tests (tests/target)"
       ${_sat_tests_default})
option(SAT_INSTALL "Install sat::sat, sat::eps, their headers and the CMake package sat"
       ${SAT_IS_TOP_LEVEL})
option(SAT_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(SAT_COVERAGE "Build everything with gcov instrumentation, unoptimised (tests/coverage/run)" OFF)

if(SAT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# -O0 so that every source line keeps its own counter and branches are those of the source,
# not of the optimiser (folded, duplicated or turned into conditional moves).
if(SAT_COVERAGE)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "SAT_COVERAGE needs gcc (gcov data for gcovr): cmake --preset host-coverage")
  endif()
  add_compile_options(--coverage -O0)
  add_link_options(--coverage)
endif()

add_subdirectory(lib)
add_subdirectory(firmware)
# The tests exercise the XCP slave (the host suites, the fuzzer, the target images).
if(SAT_BUILD_TESTS AND NOT SAT_WITH_XCP)
  message(FATAL_ERROR "SAT_WITH_XCP=OFF builds no XCP slave, which the tests exercise: "
                      "configure it with -DSAT_BUILD_TESTS=OFF")
endif()

# --- MCU ports (firmware/port/{blank,mps2}) --------------------------------------------------
# Both ports build in this repository's own builds, host and cross (cmake/toolchains/, presets
# cortex-*).
if(SAT_IS_TOP_LEVEL)
  add_subdirectory(firmware/port/blank)
  add_subdirectory(firmware/port/mps2)
endif()
# --- end of the MCU ports block ------------------------------------------------------------

if(SAT_INSTALL)
  include(${CMAKE_CURRENT_LIST_DIR}/cmake/sat_package.cmake)
endif()

# The tests: a cross build's run on the target (tests/target, the images ctest runs under
# QEMU), a host build's on the host.
if(SAT_BUILD_TESTS)
  enable_testing()
  if(CMAKE_CROSSCOMPILING)
    add_subdirectory(tests/target)
  else()
    add_subdirectory(host_tools)
    add_subdirectory(tests)
  endif()
endif()
