# lib/: the fixed-point SAT library. Depends on nothing but <stdint.h>, <stddef.h>, <string.h>,
# <stdbool.h>.
set(SAT_LIB_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sat_params.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sat_analytic.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sat_tire.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sat_lut.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sat_empirical.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/generated/sat_builtin_params.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/generated/sat_lut_tables.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/generated/sat_lut_measured_example.c
)
set(SAT_LIB_SOURCES ${SAT_LIB_SOURCES} PARENT_SCOPE)

add_library(sat STATIC ${SAT_LIB_SOURCES})
target_include_directories(sat PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(sat PROPERTIES POSITION_INDEPENDENT_CODE ON)
sat_target_warnings(sat)

# Proof that lib/ uses no float, double, malloc or libm: the same sources compiled with those
# names poisoned. Part of `all`, so a violation breaks the build.
add_library(sat_no_float OBJECT ${SAT_LIB_SOURCES})
target_include_directories(sat_no_float PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(sat_no_float PRIVATE -include ${PROJECT_SOURCE_DIR}/cmake/sat_no_float.h)
sat_target_warnings(sat_no_float)
