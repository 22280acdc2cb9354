cmake_minimum_required(VERSION 3.20)
project(sat_ecu VERSION 0.1.0 LANGUAGES C)

# lib/ and the firmware core are C99 on every target; the host builds add tests and tools.
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(cmake/sat_warnings.cmake)

option(SAT_BUILD_TESTS "Build the unit tests, the Python bindings and the benchmarks" ON)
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

if(SAT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(host_tools)
  add_subdirectory(tests)
endif()
