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
