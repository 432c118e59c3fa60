# One thin executable a tool: parse options, call the library, write files.
add_library(handpose_tool_common STATIC common/run_tool.cc)
target_include_directories(handpose_tool_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handpose_tool_common PUBLIC handpose::core CLI11::CLI11)
handpose_set_warnings(handpose_tool_common)
handpose_add_sanitizers(handpose_tool_common)

handpose_add_tool(NAME evaluate SOURCES evaluate/main.cc DEPS handpose::eval handpose::forest handpose_tool_common)
handpose_add_tool(NAME hand-model SOURCES hand_model/main.cc DEPS handpose::model handpose_tool_common)
handpose_add_tool(NAME make-hand-model SOURCES make_hand_model/main.cc DEPS handpose::model handpose_tool_common)
handpose_add_tool(NAME synth SOURCES synth/main.cc DEPS handpose::synth handpose_tool_common opencv_imgproc)
handpose_add_tool(NAME train-forest SOURCES train_forest/main.cc DEPS handpose::forest handpose_tool_common)
handpose_add_tool(NAME segment SOURCES segment/main.cc DEPS handpose::forest handpose_tool_common)
handpose_add_tool(NAME label-hands SOURCES label_hands/main.cc DEPS handpose::forest handpose_tool_common nlohmann_json::nlohmann_json)
