# Install rules and the CMake package `sat` (SAT_INSTALL, default ON when the checkout is the
# top-level project). A consumer writes
#   find_package(sat 0.3 CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE sat::eps)   # or sat::sat for lib/ alone
# and gets the same targets as a project that adds the checkout (examples/).
#
# Installed: libsat.a (sat::sat) and libeps_core.a (sat::eps, the loop core without a port;
# it links sat::sat), the headers of lib/include and firmware/include (<sat/...>, <eps/...>),
# <libdir>/cmake/sat/{satConfig,satConfigVersion,satTargets*}.cmake and the licence.
#
# Compatibility SameMinorVersion: while the major version is 0 a minor step may change the API
# (0.3.0 changed eps_params_switch() and eps_config_t), so a request for 0.3 accepts 0.3.x at
# or above the version asked for, and neither 0.2 nor 0.4; SameMajorVersion would let 0.4
# satisfy find_package(sat 0.3). The version file also checks the pointer size (the libraries
# are built for one target).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SAT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/sat CACHE STRING
    "Where the CMake package sat is installed, relative to the prefix")

install(TARGETS sat eps_core EXPORT satTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/ ${PROJECT_SOURCE_DIR}/firmware/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT satTargets NAMESPACE sat:: FILE satTargets.cmake
        DESTINATION ${SAT_INSTALL_CMAKEDIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/satConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/satConfig.cmake
                              INSTALL_DESTINATION ${SAT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/satConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/satConfig.cmake ${PROJECT_BINARY_DIR}/satConfigVersion.cmake
        DESTINATION ${SAT_INSTALL_CMAKEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CHANGELOG.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
