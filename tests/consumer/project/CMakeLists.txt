# A program outside the handpose tree, built against an installed handpose.
cmake_minimum_required(VERSION 3.25)
project(handpose_consumer LANGUAGES CXX)
find_package(handpose CONFIG REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE handpose::handpose)
