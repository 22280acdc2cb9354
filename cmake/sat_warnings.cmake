# Warnings are errors on every target of the project.
function(sat_target_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wconversion -Wsign-conversion -Wshadow -Wstrict-prototypes
    -Wmissing-prototypes -Wundef -Wcast-align -Werror)
endfunction()
