# Checks on lib/ as a whole (each proves it can fail: see the negative controls).

# No float, no malloc, no libm: sat_no_float (lib/CMakeLists.txt) compiles lib/ with those
# names poisoned. Negative control: the same poison must reject a file that uses double.
add_test(NAME lib_no_float_poison_rejects_double
  COMMAND ${CMAKE_C_COMPILER} -std=c99 -fsyntax-only
          -include ${PROJECT_SOURCE_DIR}/cmake/sat_no_float.h
          ${CMAKE_CURRENT_SOURCE_DIR}/uses_double.c)
set_tests_properties(lib_no_float_poison_rejects_double PROPERTIES WILL_FAIL TRUE)

# Link-level proof (not in sanitizer or coverage builds, whose objects call the sanitizer or
# gcov runtime): the only external symbols libsat.a needs are in an allow-list
# (memset; nothing from libm, no malloc, no soft-float or 64-bit division helpers).
if(NOT SAT_SANITIZE AND NOT SAT_COVERAGE)
add_test(NAME lib_undefined_symbols
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${CMAKE_NM} $<TARGET_FILE:sat>)
# Negative control: the checker must flag an object that calls sqrt().
add_library(sat_check_bad_object OBJECT calls_sqrt.c)
add_test(NAME lib_undefined_symbols_rejects_sqrt
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${CMAKE_NM}
          $<TARGET_OBJECTS:sat_check_bad_object>
  COMMAND_EXPAND_LISTS)
set_tests_properties(lib_undefined_symbols_rejects_sqrt PROPERTIES WILL_FAIL TRUE)
# Negative control: clean objects that nm cannot read, here lib/'s object list passed as one
# argument (a;b;c), must fail the check, not pass it with nothing listed.
add_test(NAME lib_undefined_symbols_rejects_unreadable
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${CMAKE_NM}
          "$<TARGET_OBJECTS:sat_no_float>")
set_tests_properties(lib_undefined_symbols_rejects_unreadable PROPERTIES WILL_FAIL TRUE)
endif()
