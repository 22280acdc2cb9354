# sat_a2l(TARGET OUTPUT): the A2L file of the XCP slave of the linked image TARGET (an
# executable that links the firmware core), written to OUTPUT after TARGET is linked and again
# when the generator or the map's source changes: `sat-gen a2l --elf <image> -o OUTPUT`
# (host_tools/sat_tools/gen/a2l.py, docs/xcp.md "The A2L"), run by the checkout's .venv/
# (host_tools/setup), part of `all`. Without that Python, or without pyelftools and sat_tools
# in it, the rule is left out with a STATUS message: the build goes on without the A2L.
# SAT_A2L=OFF leaves it out as well. A2L rules are added by this repository's own builds only.
option(SAT_A2L "Generate the A2L files of the firmware images (sat-gen a2l, the checkout's .venv)" ON)
set(SAT_A2L_PYTHON "${CMAKE_CURRENT_LIST_DIR}/../.venv/bin/python" CACHE FILEPATH
    "the Python that runs sat-gen a2l (the checkout's .venv)")

function(sat_a2l target output)
  if(NOT SAT_A2L)
    return()
  endif()
  # checked once per configure run, so that a configure after host_tools/setup finds it
  get_property(checked GLOBAL PROPERTY SAT_A2L_READY SET)
  if(NOT checked)
    set(ready OFF)
    if(EXISTS "${SAT_A2L_PYTHON}")
      execute_process(COMMAND "${SAT_A2L_PYTHON}" -c "import elftools, sat_tools.gen.a2l"
                      RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(ready ON)
      endif()
    endif()
    set_property(GLOBAL PROPERTY SAT_A2L_READY ${ready})
    if(NOT ready)
      message(STATUS "sat_a2l: no A2L files: ${SAT_A2L_PYTHON} is missing or lacks sat_tools and "
                     "pyelftools (host_tools/setup installs them; then configure again)")
    endif()
  endif()
  get_property(ready GLOBAL PROPERTY SAT_A2L_READY)
  if(NOT ready)
    return()
  endif()
  set(root "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/..")
  set(tools "${root}/host_tools/sat_tools")
  add_custom_command(OUTPUT "${output}"
    COMMAND "${SAT_A2L_PYTHON}" -m sat_tools.gen.cli a2l --elf $<TARGET_FILE:${target}> -o "${output}"
    COMMAND "${CMAKE_COMMAND}" -E touch "${output}"
    DEPENDS ${target} "${tools}/gen/a2l.py" "${tools}/spec/xcp_map.py" "${tools}/model/params.py"
            "${tools}/gen/cli.py" "${tools}/gen/jobs.py" "${tools}/data/sat_params.toml"
            "${tools}/data/xcp.aml"
            "${root}/firmware/can/sat_ecu.dbc" "${root}/lib/include/sat/sat.h"
    COMMENT "sat-gen a2l: ${output} from ${target}"
    VERBATIM)
  add_custom_target(${target}_a2l ALL DEPENDS "${output}")
endfunction()
