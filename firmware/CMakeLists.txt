# firmware/: the portable core (codec, E2E Profile 1, parameter slots, loop), its ports and
# eps-sim. CAN protocol v1 is can/sat_ecu.dbc; the core depends on lib/ and include/eps/eps_port.h.
set(EPS_CORE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/eps_e2e.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/eps_codec.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/generated/eps_protocol.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/eps_params.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/eps_loop.c
)
set(EPS_CORE_SOURCES ${EPS_CORE_SOURCES} PARENT_SCOPE)
set(EPS_CORE_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include)
set(EPS_CORE_INCLUDE_DIRS ${EPS_CORE_INCLUDE_DIRS} PARENT_SCOPE)
set(EPS_FAKE_PORT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/port/fake/eps_port_fake.c PARENT_SCOPE)

add_library(eps_core STATIC ${EPS_CORE_SOURCES})
target_include_directories(eps_core PUBLIC ${EPS_CORE_INCLUDE_DIRS})
target_link_libraries(eps_core PUBLIC sat)
set_target_properties(eps_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
sat_target_warnings(eps_core)

# Proof that the core uses no float, malloc, stdio, sockets or OS clock: the same sources
# compiled with those names poisoned (part of `all`). The link-level check is in tests/firmware.
add_library(eps_core_no_os OBJECT ${EPS_CORE_SOURCES})
target_include_directories(eps_core_no_os PRIVATE ${EPS_CORE_INCLUDE_DIRS}
                                                  ${PROJECT_SOURCE_DIR}/lib/include)
target_compile_options(eps_core_no_os PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/src/eps_no_os.h)
sat_target_warnings(eps_core_no_os)

# The RAM port of the tests, the fuzzer, the benchmark and the Python bindings.
add_library(eps_port_fake STATIC port/fake/eps_port_fake.c)
target_include_directories(eps_port_fake PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/port/fake
                                                ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(eps_port_fake PROPERTIES POSITION_INDEPENDENT_CODE ON)
sat_target_warnings(eps_port_fake)

if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  # eps-sim: the core on SocketCAN (--attach-measured gives a slot lib/'s example table).
  add_executable(eps-sim port/linux/main.c port/linux/eps_port_linux.c
                         port/linux/eps_sim_args.c)
  target_include_directories(eps-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/port/linux)
  target_link_libraries(eps-sim PRIVATE eps_core)
  sat_target_warnings(eps-sim)
endif()

if(SAT_BUILD_TESTS)
  # libeps_py.so: the core and the fake port for pytest (tests/python/eps_ctypes.py).
  add_library(eps_py SHARED py/eps_py.c)
  target_link_libraries(eps_py PRIVATE eps_core eps_port_fake)
  sat_target_warnings(eps_py)
endif()
