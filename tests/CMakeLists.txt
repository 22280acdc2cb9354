# cmocka: the CMake package of newer cmocka exports cmocka::cmocka; Debian's 1.1.5 only sets
# CMOCKA_INCLUDE_DIR / CMOCKA_LIBRARIES. Support both.
find_package(cmocka CONFIG REQUIRED)
if(NOT TARGET cmocka::cmocka)
  add_library(cmocka::cmocka INTERFACE IMPORTED)
  set_target_properties(cmocka::cmocka PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${CMOCKA_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${CMOCKA_LIBRARIES}")
endif()

# One executable per suite, each its own test.
function(sat_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cmocka::cmocka)
  sat_target_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

add_subdirectory(unit)
add_subdirectory(firmware)
add_subdirectory(fuzz)
add_subdirectory(lib_checks)
add_subdirectory(bench)
# The consumer's view (tests/consumer): headers, the documents' samples, the ABI check, product
# and cross builds. Once, in the plain host build: the sanitizer and coverage builds' archives
# need their runtimes, which a consumer's link does not add.
if(NOT SAT_SANITIZE AND NOT SAT_COVERAGE)
  add_subdirectory(consumer)
endif()
