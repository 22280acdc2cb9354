# Benchmarks (not tests): `cmake --build --preset host --target bench`.
add_executable(bench_eval bench_eval.c)
target_link_libraries(bench_eval PRIVATE sat)
add_custom_target(bench
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_bench.sh $<TARGET_FILE:bench_eval>
  DEPENDS bench_eval USES_TERMINAL
  COMMENT "bench: cost of one eval (instructions by callgrind, ns on the host)")
