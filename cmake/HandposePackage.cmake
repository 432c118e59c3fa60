# Install rules and the package config behind find_package(handpose CONFIG REQUIRED).
include(CMakePackageConfigHelpers)

add_library(handpose_all INTERFACE)
add_library(handpose::handpose ALIAS handpose_all)
set_target_properties(handpose_all PROPERTIES EXPORT_NAME handpose)
foreach(module ${HANDPOSE_MODULES})
  target_link_libraries(handpose_all INTERFACE handpose::${module})
endforeach()
install(TARGETS handpose_all EXPORT handposeTargets)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/handpose)
install(EXPORT handposeTargets NAMESPACE handpose:: DESTINATION ${config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/handposeConfig.cmake.in
    ${PROJECT_BINARY_DIR}/handposeConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/handposeConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/handposeConfig.cmake ${PROJECT_BINARY_DIR}/handposeConfigVersion.cmake
        DESTINATION ${config_dir})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/handpose)
