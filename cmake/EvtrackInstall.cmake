include(CMakePackageConfigHelpers)
install(EXPORT evtrackTargets NAMESPACE evtrack:: DESTINATION lib/cmake/evtrack)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/evtrackConfig.cmake.in
    ${CMAKE_BINARY_DIR}/evtrackConfig.cmake INSTALL_DESTINATION lib/cmake/evtrack)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/evtrackConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/evtrackConfig.cmake ${CMAKE_BINARY_DIR}/evtrackConfigVersion.cmake
        DESTINATION lib/cmake/evtrack)
install(FILES ${PROJECT_SOURCE_DIR}/cmake/EvtrackDependencies.cmake DESTINATION lib/cmake/evtrack)
