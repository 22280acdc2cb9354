# firmware/port/mps2: the port of QEMU's mps2 boards (eps_port_mps2.h). A cross build with
# SAT_MPS2_MACHINE set (presets cortex-m3, cortex-m4f, cortex-m7) gets the library
# eps_port_mps2, the start-up object eps_mps2_startup and eps_mps2_image(<executable>), which
# links an executable as an image for the board (vector table at 0, mps2.ld). A host build
# compiles the C sources only, with the project's warnings (tests/static/run analyses them).
if(CMAKE_CROSSCOMPILING)
  if(NOT SAT_MPS2_MACHINE)
    return()
  endif()
  enable_language(ASM)
  add_library(eps_port_mps2 STATIC eps_port_mps2.c eps_mps2_io.c)
  target_include_directories(eps_port_mps2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                  ${PROJECT_SOURCE_DIR}/firmware/include)
  sat_target_warnings(eps_port_mps2)

  add_library(eps_mps2_startup OBJECT startup_mps2.S)
  target_compile_options(eps_mps2_startup PRIVATE -Wall -Werror -Wa,--fatal-warnings)

  set(EPS_MPS2_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld CACHE INTERNAL "")
  # eps_mps2_image(target): the start-up code, the port and the memory map into an executable
  # (its main's result is the exit status); writes <target>.map next to it.
  function(eps_mps2_image target)
    target_link_libraries(${target} PRIVATE eps_mps2_startup eps_port_mps2)
    target_link_options(${target} PRIVATE -nostartfiles -T${EPS_MPS2_LINKER_SCRIPT}
                        -Wl,-Map=$<TARGET_FILE:${target}>.map)
    set_target_properties(${target} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${EPS_MPS2_LINKER_SCRIPT})
  endfunction()
else()
  add_library(eps_port_mps2_host_check OBJECT eps_port_mps2.c eps_mps2_io.c)
  target_include_directories(eps_port_mps2_host_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                              ${PROJECT_SOURCE_DIR}/firmware/include)
  sat_target_warnings(eps_port_mps2_host_check)
endif()
