include(GoogleTest)

# The small library every suite shares: where ../shared/data is, scratch folders, small fixtures.
add_library(handpose_testing STATIC testing/test_data.cc testing/temp_dir.cc testing/small_filesystem.cc)
add_library(handpose::testing ALIAS handpose_testing)
target_include_directories(handpose_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handpose_testing PUBLIC handpose::core GTest::gtest)
target_compile_definitions(handpose_testing PRIVATE
    HANDPOSE_SHARED_DATA_DIR="${HANDPOSE_SHARED_DATA_DIR}"
    HANDPOSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HANDPOSE_BINARY_DIR="${PROJECT_BINARY_DIR}")
handpose_set_warnings(handpose_testing)
handpose_add_sanitizers(handpose_testing)

# Fixtures of the model module (the shared LibHand model).
add_library(handpose_testing_model STATIC testing/libhand_model.cc)
add_library(handpose::testing_model ALIAS handpose_testing_model)
target_link_libraries(handpose_testing_model PUBLIC handpose_testing handpose::model)
handpose_set_warnings(handpose_testing_model)
handpose_add_sanitizers(handpose_testing_model)

# Fixtures of the render module (the CPU reference rasteriser).
add_library(handpose_testing_render STATIC testing/reference_rasterizer.cc)
add_library(handpose::testing_render ALIAS handpose_testing_render)
target_link_libraries(handpose_testing_render PUBLIC handpose_testing_model handpose::render)
handpose_set_warnings(handpose_testing_render)
handpose_add_sanitizers(handpose_testing_render)

add_subdirectory(core)
add_subdirectory(eval)
add_subdirectory(model)
add_subdirectory(render)
add_subdirectory(synth)
add_subdirectory(forest)
add_subdirectory(fit)
add_subdirectory(optim)
add_subdirectory(calib)
add_subdirectory(convnet)
add_subdirectory(ik)
add_subdirectory(track)
if(HANDPOSE_BUILD_TOOLS)
  add_subdirectory(tools)
  add_subdirectory(docs)
endif()
add_subdirectory(consumer)
