# Firmware core tests: cmocka suites through the fake port (one executable each), and the
# link-level proof that the core needs nothing from an OS.
foreach(suite e2e codec params background loop loop_rules loop_limits measured rounding envelope faults xcp xcp_map
              grip)
  sat_unit_test(test_eps_${suite} test_eps_${suite}.c)
  target_link_libraries(test_eps_${suite} PRIVATE eps_core eps_port_fake)
endforeach()

# eps-sim's option parser (getopt_long) and its HMAC key check, on their own: Linux only, as
# eps-sim.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  sat_unit_test(test_eps_sim_args test_eps_sim_args.c
                ${PROJECT_SOURCE_DIR}/firmware/port/linux/eps_sim_args.c
                ${PROJECT_SOURCE_DIR}/firmware/port/linux/eps_sim_toml.c)
  target_include_directories(test_eps_sim_args PRIVATE ${PROJECT_SOURCE_DIR}/firmware/port/linux)
  target_link_libraries(test_eps_sim_args PRIVATE eps_core)
  # eps-sim's HMAC key check, on OpenSSL's libcrypto as eps-sim links it
  find_package(OpenSSL REQUIRED COMPONENTS Crypto)
  sat_unit_test(test_eps_sim_key test_eps_sim_key.c
                ${PROJECT_SOURCE_DIR}/firmware/port/linux/eps_sim_key.c)
  target_include_directories(test_eps_sim_key PRIVATE ${PROJECT_SOURCE_DIR}/firmware/port/linux)
  target_link_libraries(test_eps_sim_key PRIVATE eps_core OpenSSL::Crypto)
endif()

# The core plus lib/ (their non-PIC objects) need no external symbol but memset/memcpy: no malloc, no stdio, no
# sockets, no clock, no libm, no 64-bit division helpers (the negative control of the checker
# is tests/lib_checks). Not in sanitizer or coverage builds (their objects call the sanitizer
# or gcov runtime).
if(NOT SAT_SANITIZE AND NOT SAT_COVERAGE)
  add_test(NAME eps_core_undefined_symbols
    COMMAND ${PROJECT_SOURCE_DIR}/tests/lib_checks/check_symbols.sh ${CMAKE_NM}
            $<TARGET_OBJECTS:eps_core_no_os> $<TARGET_OBJECTS:sat_no_float>
    COMMAND_EXPAND_LISTS)
endif()
