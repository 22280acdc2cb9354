# libsat_py.so: lib/ plus batch entry points, loaded by sat_tools.verify.clib (ctypes) for the
# exhaustive C-versus-reference comparison.
add_library(sat_py SHARED native/sat_py.c ${SAT_LIB_SOURCES})
target_include_directories(sat_py PRIVATE ${PROJECT_SOURCE_DIR}/lib/include
                                          ${PROJECT_SOURCE_DIR}/lib/src)
sat_target_warnings(sat_py)
