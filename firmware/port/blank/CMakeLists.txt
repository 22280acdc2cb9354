# firmware/port/blank: the template of a port (eps_port_blank.h), built in every configuration
# of this repository with the project's warnings: it compiles wherever the core does.
add_library(eps_port_blank STATIC eps_port_blank.c)
target_include_directories(eps_port_blank PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                 ${PROJECT_SOURCE_DIR}/firmware/include)
sat_target_warnings(eps_port_blank)
