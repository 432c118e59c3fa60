# Installs handpose into a scratch prefix, then configures, builds and runs a tiny outside program
# that finds it with find_package(handpose CONFIG REQUIRED): the check that the package config,
# exported targets and installed headers work for users.
add_test(NAME consumer_build
         COMMAND ${CMAKE_COMMAND}
                 -DHANDPOSE_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DSHARED_DATA_DIR=${HANDPOSE_SHARED_DATA_DIR}
                 -DHANDPOSE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.cmake)
set_tests_properties(consumer_build PROPERTIES LABELS consumer TIMEOUT 600)
