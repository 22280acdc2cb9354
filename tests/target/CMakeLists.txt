# tests/target: what a cross build (presets cortex-*) builds and tests on the target. Added by
# the top-level CMakeLists.txt in cross builds only.
#  - eps_blank_image: the core, lib/ and the blank port linked for the preset's CPU (any preset),
#    and where the objects call libgcc to divide (check_division.sh); its A2L file.
#  - with SAT_MPS2_MACHINE (cortex-m3, cortex-m4f, cortex-m7): images of the mps2 port, each a
#    ctest run by qemu-run on that QEMU machine: lib/'s and the loop's cmocka suites (through
#    the cmocka.h of cmocka/), the port's own test, the golden vectors against the host build,
#    and the negative controls (corrupted expected values, failed assertions, exit status,
#    fault).
add_executable(eps_blank_image blank_link.c)
target_link_libraries(eps_blank_image PRIVATE eps_port_blank eps_core)
target_link_options(eps_blank_image PRIVATE --specs=nosys.specs
                    -Wl,-Map=$<TARGET_FILE:eps_blank_image>.map)
set_target_properties(eps_blank_image PROPERTIES SUFFIX ".elf")
sat_target_warnings(eps_blank_image)
# eps_blank_image.a2l: the A2L file of the image's XCP slave (sat-gen a2l reads its map's
# descriptor from the ELF32 image, docs/xcp.md "The A2L"); skipped without the checkout's .venv/.
include(${PROJECT_SOURCE_DIR}/cmake/sat_a2l.cmake)
sat_a2l(eps_blank_image ${CMAKE_CURRENT_BINARY_DIR}/eps_blank_image.a2l)

# Divisions on the target (any preset; no QEMU): lib/'s evaluators call no division helper of
# libgcc at all, the loop's per-tick functions none for a 64-bit division (on the M0+, which
# has no divide instruction, 32-bit ones are helpers too; elsewhere none at all): every
# 64-bit division is in an init function. Static functions inlined into these are covered,
# others not. Negative control: the check must see the call of divides.c.
set(SAT_DIVISION_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_division.sh ${CMAKE_OBJDUMP})
set(any_division "__aeabi_[a-z]*div[a-z]*|__[a-z]*(div|mod)[a-z]*[0-9]")
set(division_64 "__aeabi_u?ldivmod|__u?(div|mod)di3|__udivmoddi4")
if(SAT_ARM_CPU_FLAGS MATCHES "cortex-m0")
  set(tick_division ${division_64})
else()
  set(tick_division ${any_division})
endif()
add_test(NAME target_eval_calls_no_division
  COMMAND ${SAT_DIVISION_CHECK} "sat_analytic_eval[a-z_]*|sat_lut_model_eval[a-z_]*|sat_lut_at|sat_tire_eval"
          ${any_division} $<TARGET_FILE:sat>)
add_test(NAME target_tick_calls_no_division
  COMMAND ${SAT_DIVISION_CHECK}
          "eps_loop_tick|eps_e2e_[a-z0-9_]+|eps_(pack|unpack)_[a-z0-9_]+|eps_params_(write|switch|attach|table|tire|active|staged)|eps_torque_trunc_mNm_to_dNm|eps_xcp_[a-z0-9_]+"
          ${tick_division} $<TARGET_FILE:eps_core>)
# Every function of the XCP slave runs in a tick (eps_xcp*.c and its generated files): none
# divides either.
add_test(NAME target_xcp_calls_no_division
  COMMAND ${SAT_DIVISION_CHECK} "[a-z_0-9]+" ${tick_division}
          "$<FILTER:$<TARGET_OBJECTS:eps_core>,INCLUDE,eps_xcp>"
  COMMAND_EXPAND_LISTS)
add_library(target_divides OBJECT divides.c)
sat_target_warnings(target_divides)
add_test(NAME target_division_check_sees_a_division
  COMMAND ${SAT_DIVISION_CHECK} target_divides ${division_64} $<TARGET_OBJECTS:target_divides>)
set_tests_properties(target_division_check_sees_a_division PROPERTIES WILL_FAIL TRUE)

if(NOT SAT_MPS2_MACHINE)
  return()
endif()

set(SAT_TARGET_TIMEOUT 120 CACHE STRING "seconds one target image may run under QEMU")
set(SAT_QEMU_RUN ${CMAKE_CURRENT_SOURCE_DIR}/qemu-run)

# The cmocka.h of the target: runner and assertions on the port's console.
add_library(sat_target_cmocka STATIC cmocka/cmocka_target.c)
target_include_directories(sat_target_cmocka PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cmocka)
target_link_libraries(sat_target_cmocka PUBLIC eps_port_mps2)
sat_target_warnings(sat_target_cmocka)

# sat_target_test(NAME SOURCE... [LIBS lib...] [RUN qemu-run option...]): an image and its ctest
function(sat_target_test name)
  cmake_parse_arguments(arg "" "" "LIBS;RUN" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${arg_LIBS})
  eps_mps2_image(${name})
  sat_target_warnings(${name})
  add_test(NAME target_${name}
           COMMAND ${SAT_QEMU_RUN} --timeout ${SAT_TARGET_TIMEOUT} ${arg_RUN}
                   ${SAT_MPS2_MACHINE} $<TARGET_FILE:${name}>)
  set_tests_properties(target_${name} PROPERTIES TIMEOUT ${SAT_TARGET_TIMEOUT})
endfunction()

# The cmocka suites of the host, unchanged: lib/ (not test_sat_analytic, whose reference
# needs unsigned __int128, nor test_sat_empirical, whose reference is double: the golden
# vectors below cover both models bit for bit) and the loop core on the fake port.
foreach(suite params tire lut lut_model_limits)
  sat_target_test(test_sat_${suite} ${PROJECT_SOURCE_DIR}/tests/unit/test_sat_${suite}.c
                  LIBS sat sat_target_cmocka)
endforeach()
foreach(suite e2e codec params loop loop_limits measured xcp xcp_map)
  sat_target_test(test_eps_${suite} ${PROJECT_SOURCE_DIR}/tests/firmware/test_eps_${suite}.c
                  LIBS eps_core eps_port_fake sat_target_cmocka)
  target_include_directories(test_eps_${suite} PRIVATE ${PROJECT_SOURCE_DIR}/tests/firmware)
endforeach()

# The port itself, on guest-instruction time (--icount), and its console's conversions.
sat_target_test(test_mps2_port test_mps2_port.c LIBS eps_core sat_target_cmocka
  RUN --icount --expect-output "^printf: \\[-42\\] \\[   42\\] \\[42   \\|\\] \\[-0042\\] \\[4000000000\\] \\[beef\\] \\[0XBEEF\\] \\[0\\] \\[-9223372036854775808\\] \\[18446744073709551615\\] \\[str\\] \\[c\\] \\[ ab\\] \\[%\\] \\[7\\] \\[-7\\] \\[255\\] \\[-1\\]$")
target_include_directories(test_mps2_port PRIVATE ${PROJECT_SOURCE_DIR}/tests/firmware)

# The harness: failed assertions, an exit status and a fault must come out as they are.
sat_target_test(cmocka_selftest cmocka/cmocka_selftest.c LIBS sat_target_cmocka
                RUN --expect-exit 2
                    --expect-output "cmocka_selftest.c:[0-9]+: failure: 1 \\(0x1\\) != 2 \\(0x2\\)$"
                    --expect-output "failure: frame 0x111 #3 not sent$"
                    --expect-output "^\\[       OK \\] test_after_the_failures$"
                    --expect-output "^\\[  FAILED  \\] 2 test\\(s\\)\\.$")
sat_target_test(exit_status exit_status.c RUN --expect-exit 7 --expect-output "returning 7")
sat_target_test(exit_status_fault exit_status.c
                RUN --expect-exit 3 --expect-output "unexpected exception 3 ")
target_compile_definitions(exit_status_fault PRIVATE SAT_TARGET_FAULT)

# Golden vectors: the expected outputs come from lib/ compiled by the host's C compiler, with
# the host preset's optimisation and warnings (golden/sat_golden_gen.c, built and run here: a
# cross build needs no host build first).
find_program(SAT_HOST_C_COMPILER NAMES cc gcc clang
             DOC "the host's C compiler (the golden vectors' generator)")
if(NOT SAT_HOST_C_COMPILER)
  message(FATAL_ERROR "tests/target: no host C compiler (cc, gcc, clang) for the golden vectors")
endif()
set(golden_gen ${CMAKE_CURRENT_BINARY_DIR}/sat_golden_gen)
file(GLOB golden_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/include/sat/*.h
     ${PROJECT_SOURCE_DIR}/lib/src/*.h ${PROJECT_SOURCE_DIR}/lib/src/generated/*.h)
add_custom_command(OUTPUT ${golden_gen}
  COMMAND ${SAT_HOST_C_COMPILER} -std=c99 -O2 -DNDEBUG -Wall -Wextra -Wconversion -Wsign-conversion
          -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wundef -Wcast-align -Werror
          -I${PROJECT_SOURCE_DIR}/lib/include -I${PROJECT_SOURCE_DIR}/lib/src
          -I${CMAKE_CURRENT_SOURCE_DIR}/golden -o ${golden_gen}
          ${CMAKE_CURRENT_SOURCE_DIR}/golden/sat_golden_gen.c ${SAT_LIB_SOURCES}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/sat_golden_gen.c
          ${CMAKE_CURRENT_SOURCE_DIR}/golden/sat_golden.h ${SAT_LIB_SOURCES} ${golden_headers}
  COMMENT "sat_golden_gen: lib/ for the host"
  VERBATIM)

# golden_image(NAME [--corrupt grid|edge] RUN ...): the data header and the image that checks it
function(golden_image name)
  cmake_parse_arguments(arg "" "" "GEN;RUN" ${ARGN})
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  string(REPLACE ";" " " gen_args "${arg_GEN}")
  add_custom_command(OUTPUT ${dir}/sat_golden_data.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    COMMAND ${golden_gen} ${arg_GEN} ${dir}/sat_golden_data.h
    DEPENDS ${golden_gen}
    COMMENT "sat_golden_gen ${gen_args}: ${name}/sat_golden_data.h"
    VERBATIM)
  sat_target_test(${name} golden/test_golden.c ${dir}/sat_golden_data.h LIBS sat
                  RUN ${arg_RUN})
  target_include_directories(${name} PRIVATE ${dir} ${CMAKE_CURRENT_SOURCE_DIR}/golden)
endfunction()
golden_image(test_golden)
# Negative controls: one expected value changed; the check must fail, at that place only.
golden_image(test_golden_corrupt_grid GEN --corrupt grid
  RUN --expect-exit 1
      --expect-output "^MISMATCH set 5 sat_tire_eval model 0 chunk 8 \\(slips 0\\.\\.4095 step 1\\)"
      --expect-output "chunk hashes. 1 mismatches \\(expected values corrupted on purpose\\)$")
golden_image(test_golden_corrupt_edge GEN --corrupt edge
  RUN --expect-exit 1
      --expect-output "^MISMATCH set 1 sat_tire_eval model 1 edge 10 slip "
      --expect-output "chunk hashes. 1 mismatches \\(expected values corrupted on purpose\\)$")
