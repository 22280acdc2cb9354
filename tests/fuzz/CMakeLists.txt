# tests/fuzz: the receive-path fuzz target of the firmware core.
#  - fuzz_rx_replay (every build): the harness without libFuzzer, run by ctest over the
#    corpus in the tree and 3000 pseudo-random inputs;
#  - fuzz_rx (preset `fuzz`, clang, SAT_FUZZ=ON): the libFuzzer binary, core and lib/
#    compiled with coverage, ASan and UBSan. tests/fuzz/run builds and runs it.
option(SAT_FUZZ "Build the libFuzzer targets (clang)" OFF)

# firmware/src: the XCP slave's generated command table (generated/eps_xcp_commands.h), the
# command list the model of the slave takes from it
set(_fuzz_inc ${EPS_CORE_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/lib/include
              ${PROJECT_SOURCE_DIR}/firmware/port/fake ${PROJECT_SOURCE_DIR}/tests/firmware
              ${PROJECT_SOURCE_DIR}/firmware/src)

add_executable(fuzz_rx_replay fuzz_replay.c fuzz_rx.c)
target_include_directories(fuzz_rx_replay PRIVATE ${_fuzz_inc})
target_link_libraries(fuzz_rx_replay PRIVATE eps_core eps_port_fake)
sat_target_warnings(fuzz_rx_replay)
add_test(NAME fuzz_rx_replay
         COMMAND fuzz_rx_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus --random 3000)

if(SAT_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SAT_FUZZ needs clang (cmake --preset fuzz)")
  endif()
  add_executable(fuzz_rx fuzz_rx.c ${EPS_CORE_SOURCES} ${SAT_LIB_SOURCES} ${EPS_FAKE_PORT_SOURCES})
  target_include_directories(fuzz_rx PRIVATE ${_fuzz_inc} ${PROJECT_SOURCE_DIR}/lib/src)
  target_compile_options(fuzz_rx PRIVATE -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(fuzz_rx PRIVATE -fsanitize=fuzzer,address,undefined)
  sat_target_warnings(fuzz_rx)
endif()
