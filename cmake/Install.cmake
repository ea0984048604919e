# `cmake --install build --prefix P`: headers, the library, the CLI, the
# Python module (python/CMakeLists.txt) and the CMake package config.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS coopmmr_solver coopmmr EXPORT coopmmrTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/coopmmr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS coopmmr_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(COOPMMR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/coopmmr)
install(EXPORT coopmmrTargets NAMESPACE coopmmr:: DESTINATION ${COOPMMR_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/coopmmrConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/coopmmrConfig.cmake INSTALL_DESTINATION ${COOPMMR_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/coopmmrConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/coopmmrConfig.cmake ${CMAKE_BINARY_DIR}/coopmmrConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindCoopmmrOpenCV.cmake
        DESTINATION ${COOPMMR_CMAKE_DIR})
