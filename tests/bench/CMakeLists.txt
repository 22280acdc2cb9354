# Benchmarks (not tests): `cmake --build --preset host --target bench`.
add_executable(bench_eval bench_eval.c)
target_link_libraries(bench_eval PRIVATE sat)
add_custom_target(bench
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_bench.sh $<TARGET_FILE:bench_eval>
  DEPENDS bench_eval USES_TERMINAL
  COMMENT "bench: cost of one eval (instructions by callgrind, ns on the host)")

# Firmware loop tick: `cmake --build --preset host --target bench_tick_run` (also run by `bench`).
add_executable(bench_tick bench_tick.c)
target_link_libraries(bench_tick PRIVATE eps_core eps_port_fake)
sat_target_warnings(bench_tick)
add_custom_target(bench_tick_run
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_bench_tick.sh $<TARGET_FILE:bench_tick>
  DEPENDS bench_tick USES_TERMINAL
  COMMENT "bench_tick: cost of one firmware loop tick (instructions by callgrind, ns on the host)")
add_dependencies(bench bench_tick_run)

# The XCP slave's ticks: `cmake --build --preset host --target bench_xcp_run` (also run by
# `bench`): a command of each kind, the DAQ event with every ODT, both at once (docs/xcp.md).
add_executable(bench_xcp bench_xcp.c)
target_link_libraries(bench_xcp PRIVATE eps_core eps_port_fake)
sat_target_warnings(bench_xcp)
add_custom_target(bench_xcp_run
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_bench_xcp.sh $<TARGET_FILE:bench_xcp>
  DEPENDS bench_xcp USES_TERMINAL
  COMMENT "bench_xcp: the loop ticks of the XCP slave (instructions by callgrind)")
add_dependencies(bench bench_xcp_run)

# Round trips per second and latency of the sweep against eps-sim on vcan0, next to a
# python-can echo responder (the transport's ceiling); vcan0 natively or in a VM.
add_custom_target(bench_vcan
  COMMAND ${PROJECT_SOURCE_DIR}/tests/hil/vcan-run --timeout 900 --
          ${PROJECT_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/bench_vcan.py
  DEPENDS eps-sim WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} USES_TERMINAL
  COMMENT "bench_vcan: sweep against eps-sim vs a python-can echo responder")

# lib/ and the loop tick on emulated Cortex-M cores (unicorn): instructions, a Cortex-M4 cycle
# estimate, stack and footprint. tests/bench/target/run compiles what it measures itself with
# arm-none-eabi-gcc (no cross preset needed); `cmake --build --preset host --target
# bench_target` runs it with its objects in this build directory.
add_custom_target(bench_target
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/target/run --build-dir ${CMAKE_CURRENT_BINARY_DIR}/target
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} USES_TERMINAL
  COMMENT "bench_target: lib/ and the loop tick on emulated Cortex-M0+, M4F and M7")
