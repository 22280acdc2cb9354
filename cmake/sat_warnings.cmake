# The warning flags of the project's own targets, and whether this repository is the build
# itself. Included by the top-level CMakeLists.txt and by lib/ and firmware/, so that each of
# those also works when another project adds it on its own (add_subdirectory, FetchContent).
#
# SAT_IS_TOP_LEVEL: ON when the checkout's CMakeLists.txt is the top of the build (what
# PROJECT_IS_TOP_LEVEL says from CMake 3.21; the project requires 3.20), OFF when the checkout,
# lib/ or firmware/ is part of another project.
get_filename_component(_sat_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
if(CMAKE_SOURCE_DIR STREQUAL _sat_root)
  set(SAT_IS_TOP_LEVEL ON)
else()
  set(SAT_IS_TOP_LEVEL OFF)
endif()

option(SAT_WARNINGS_AS_ERRORS
       "-Werror on the project's targets (default: ON when it is the top-level project)"
       ${SAT_IS_TOP_LEVEL})

# The flags: host_tools/setup.py reads this list too (libsat_py.so built by pip, with -Werror).
set(SAT_WARNING_FLAGS -Wall -Wextra -Wconversion -Wsign-conversion -Wshadow -Wstrict-prototypes
    -Wmissing-prototypes -Wundef -Wcast-align)

# The warning flags on a target of the project when this is the top-level build (or
# SAT_WARNINGS_AS_ERRORS is ON), -Werror when SAT_WARNINGS_AS_ERRORS is ON: a project that adds
# lib/ or the checkout gets neither unless it asks (-DSAT_WARNINGS_AS_ERRORS=ON).
function(sat_target_warnings target)
  if(SAT_IS_TOP_LEVEL OR SAT_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE ${SAT_WARNING_FLAGS})
  endif()
  if(SAT_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
