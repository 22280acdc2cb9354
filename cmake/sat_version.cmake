# The version of the repository from its one source, lib/include/sat/sat.h:
# sat_read_version(<header> <var>) sets <var> to MAJOR.MINOR.PATCH from the lines
# "#define SAT_VERSION_MAJOR <n>" (_MINOR, _PATCH), and fails the configure unless each is there
# exactly once and "#define SAT_VERSION_STRING" spells the same three numbers.
# The top-level CMakeLists.txt calls it before project(). In script mode it prints the version:
#   cmake [-DSAT_VERSION_HEADER=<header>] -P cmake/sat_version.cmake
function(sat_read_version header var)
  file(STRINGS "${header}" lines REGEX "^#define SAT_VERSION_[A-Z]+ ")
  set(numbers "")
  foreach(part MAJOR MINOR PATCH)
    set(found "")
    foreach(line IN LISTS lines)
      if(line MATCHES "^#define SAT_VERSION_${part} +([0-9]+)$")
        list(APPEND found "${CMAKE_MATCH_1}")
      endif()
    endforeach()
    list(LENGTH found n)
    if(NOT n EQUAL 1)
      message(FATAL_ERROR "${header}: needs one line '#define SAT_VERSION_${part} <number>' "
                          "(found ${n})")
    endif()
    list(APPEND numbers "${found}")
  endforeach()
  list(JOIN numbers "." version)
  if(NOT lines MATCHES "#define SAT_VERSION_STRING +\"([^\"]*)\"" OR
     NOT CMAKE_MATCH_1 STREQUAL version)
    message(FATAL_ERROR "${header}: SAT_VERSION_STRING must be \"${version}\"")
  endif()
  set(${var} "${version}" PARENT_SCOPE)
endfunction()

if(CMAKE_SCRIPT_MODE_FILE STREQUAL CMAKE_CURRENT_LIST_FILE)
  if(NOT DEFINED SAT_VERSION_HEADER)
    set(SAT_VERSION_HEADER "${CMAKE_CURRENT_LIST_DIR}/../lib/include/sat/sat.h")
  endif()
  sat_read_version("${SAT_VERSION_HEADER}" version)
  message("${version}")
endif()
