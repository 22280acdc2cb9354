# The consumer's view of the build: what a user who takes the library from the README and
# docs/integration.md compiles, links and installs. Each check has a negative control that must
# fail. The cross_* tests need arm-none-eabi-gcc (host_tools/setup --cross); without it they are
# skipped (exit 77).
find_package(Python3 3.9 COMPONENTS Interpreter REQUIRED)
set(here ${CMAKE_CURRENT_SOURCE_DIR})
set(work ${CMAKE_CURRENT_BINARY_DIR})
set(root ${PROJECT_SOURCE_DIR})

# Every public header compiles as the only include of a C file (C99, pedantic, the project's
# warnings, -Werror); an entry header (sat/sat.h, eps/eps_xcp.h) also gives NULL.
add_test(NAME consumer_headers_compile_alone
  COMMAND Python3::Interpreter ${here}/check_headers.py ${CMAKE_C_COMPILER}
          ${root}/lib/include ${root}/firmware/include -- ${SAT_WARNING_FLAGS})
add_test(NAME consumer_headers_rejects_a_header_not_alone
  COMMAND Python3::Interpreter ${here}/check_headers.py ${CMAKE_C_COMPILER}
          ${here}/fixtures/not_alone)
add_test(NAME consumer_headers_rejects_an_entry_without_null
  COMMAND Python3::Interpreter ${here}/check_headers.py ${CMAKE_C_COMPILER}
          ${here}/fixtures/no_null)
set_tests_properties(consumer_headers_rejects_a_header_not_alone
                     consumer_headers_rejects_an_entry_without_null PROPERTIES WILL_FAIL TRUE)

# The C samples of the README and docs/integration.md, each a whole translation unit, compile
# and link against libsat.a and libeps_core.a.
set(doc_samples Python3::Interpreter ${here}/check_doc_samples.py --cc ${CMAKE_C_COMPILER}
    -I ${root}/lib/include -I ${root}/firmware/include
    --lib $<TARGET_FILE:eps_core> --lib $<TARGET_FILE:sat>)
add_test(NAME consumer_doc_samples_build
  COMMAND ${doc_samples} ${root}/README.md ${root}/docs/integration.md)
add_test(NAME consumer_doc_samples_rejects_a_missing_function
  COMMAND ${doc_samples} ${here}/fixtures/broken_sample.md)
set_tests_properties(consumer_doc_samples_rejects_a_missing_function PROPERTIES WILL_FAIL TRUE)

# The ABI settings (eps/eps_loop.h): a consumer compiled with the library's (through sat::eps)
# is accepted; one compiled with another EPS_MAX_PER_TICK_LIMIT or other XCP limits, linked
# against the same archives as a Makefile project would, is refused by eps_loop_init(). Both
# on the fake port (which knows none of the ABI settings).
add_executable(consumer_abi_same abi_consumer.c)
target_link_libraries(consumer_abi_same PRIVATE eps_core eps_port_fake)
target_compile_definitions(consumer_abi_same PRIVATE ABI_EXPECT_REFUSED=0)
sat_target_warnings(consumer_abi_same)
add_test(NAME consumer_abi_same_settings_accepted COMMAND consumer_abi_same)
if("${EPS_MAX_PER_TICK_LIMIT}" STREQUAL "7")
  set(other_limit 9)
else()
  set(other_limit 7)
endif()
if("${EPS_XCP_MAX_DAQ}" STREQUAL "3")
  set(other_daq 5)
else()
  set(other_daq 3)
endif()
foreach(other EPS_MAX_PER_TICK_LIMIT=${other_limit} EPS_XCP_MAX_DAQ=${other_daq})
  string(REGEX REPLACE "=.*" "" name ${other})
  string(TOLOWER ${name} name)
  add_executable(consumer_abi_${name} abi_consumer.c)
  target_include_directories(consumer_abi_${name} PRIVATE ${root}/lib/include
                                                          ${root}/firmware/include)
  target_compile_definitions(consumer_abi_${name} PRIVATE ABI_EXPECT_REFUSED=1 ${other})
  target_link_libraries(consumer_abi_${name} PRIVATE eps_port_fake $<TARGET_FILE:eps_core>
                                                    $<TARGET_FILE:sat>)
  add_dependencies(consumer_abi_${name} eps_core sat)
  sat_target_warnings(consumer_abi_${name})
  add_test(NAME consumer_abi_other_${name}_refused COMMAND consumer_abi_${name})
endforeach()

# The checkout configured as for a product: no build type (Release), -DSAT_BUILD_TESTS=OFF (no
# executable), -DSAT_WITH_XCP=OFF (no XCP code in either archive; cfg.xcp refused). Negative
# control: the archive check must see the XCP slave in this build's libeps_core.a.
add_test(NAME consumer_product_build_without_tests_and_xcp
  COMMAND Python3::Interpreter ${here}/check_build.py --cmake ${CMAKE_COMMAND}
          --cc ${CMAKE_C_COMPILER} --generator ${CMAKE_GENERATOR} --nm ${CMAKE_NM}
          --root ${root} --work ${work}/product)
add_test(NAME consumer_xcp_check_sees_the_slave
  COMMAND Python3::Interpreter ${here}/check_build.py --nm ${CMAKE_NM}
          --no-xcp-in $<TARGET_FILE:eps_core>)
set_tests_properties(consumer_xcp_check_sees_the_slave PROPERTIES WILL_FAIL TRUE)

# Installing for Cortex-M (docs/integration.md): the toolchain file's one error without
# SAT_ARM_CPU_FLAGS; the preset cortex-m4f installed and consumed by find_package; the copy
# list built as a Makefile project for the M4F.
set(cross Python3::Interpreter ${here}/check_cross.py)
add_test(NAME consumer_cross_missing_cpu_flags_is_one_error
  COMMAND ${cross} missing-flags --cmake ${CMAKE_COMMAND} --generator ${CMAKE_GENERATOR}
          --root ${root} --work ${work}/cross_missing_flags)
add_test(NAME consumer_cross_install_m4f
  COMMAND ${cross} install --cmake ${CMAKE_COMMAND} --generator ${CMAKE_GENERATOR}
          --root ${root} --work ${work}/cross_install)
list(JOIN SAT_WARNING_FLAGS " " warning_flags)
add_test(NAME consumer_cross_copy_files_m4f
  COMMAND ${cross} copy --root ${root} --work ${work}/cross_copy "--cflags=${warning_flags}"
          --lib-sources ${SAT_LIB_SOURCES} --core-sources ${EPS_CORE_SOURCES}
          --xcp-sources ${EPS_XCP_SOURCES})
set_tests_properties(consumer_cross_missing_cpu_flags_is_one_error consumer_cross_install_m4f
                     consumer_cross_copy_files_m4f PROPERTIES SKIP_RETURN_CODE 77)
