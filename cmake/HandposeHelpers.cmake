# The three helpers every CMakeLists.txt of the project uses:
#   handpose_add_module(NAME <m> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
#     a library target handpose_<m> with the alias handpose::<m>, public headers in
#     libhandpose/<m>/include/handpose/<m>/, exported and installed.
#   handpose_add_tool(NAME <t> SOURCES ... DEPS ...)   an installed executable.
#   handpose_add_test(NAME <t> SOURCES ... DEPS ...)   a GoogleTest executable registered with CTest.
#   handpose_add_fuzzer(NAME <f> SOURCES ... DEPS ...) a libFuzzer harness (with HANDPOSE_FUZZ; else a
#     GoogleTest of it) and the CTest test fuzz_replay.<f>, which runs the committed inputs of
#     fuzz/corpus/<f>/ through it.

set(HANDPOSE_MODULES "" CACHE INTERNAL "Modules of libhandpose, bottom up")

function(handpose_set_warnings target)
  # -Wno-restrict: GCC 12 reports false -Wrestrict positives inside libstdc++'s string concatenation
  # at -O2 (GCC bug 105329).
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(HANDPOSE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# ASan and UBSan on a target and everything linking it (HANDPOSE_SANITIZE, which HANDPOSE_FUZZ sets), or
# ThreadSanitizer (HANDPOSE_TSAN); with HANDPOSE_FUZZ also libFuzzer's coverage instrumentation, so that
# the harnesses see the library's branches.
function(handpose_add_sanitizers target)
  if(HANDPOSE_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer
                                            -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
  if(HANDPOSE_TSAN)
    target_compile_options(${target} PUBLIC -fsanitize=thread -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=thread)
  endif()
  if(HANDPOSE_FUZZ)
    target_compile_options(${target} PUBLIC -fsanitize=fuzzer-no-link)
  endif()
endfunction()

function(handpose_add_module)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target handpose_${ARG_NAME})
  add_library(${target} ${ARG_SOURCES})
  add_library(handpose::${ARG_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_NAME} OUTPUT_NAME handpose_${ARG_NAME}
                                             POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  handpose_set_warnings(${target})
  handpose_add_sanitizers(${target})
  install(TARGETS ${target} EXPORT handposeTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(HANDPOSE_MODULES ${HANDPOSE_MODULES} ${ARG_NAME} CACHE INTERNAL "Modules of libhandpose, bottom up")
endfunction()

function(handpose_add_tool)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} CLI11::CLI11)
  handpose_set_warnings(${ARG_NAME})
  handpose_add_sanitizers(${ARG_NAME})
  install(TARGETS ${ARG_NAME} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# RESOURCE_LOCK names what the suite's tests hold one at a time (e.g. the local Slurm cluster).
function(handpose_add_test)
  cmake_parse_arguments(ARG "" "NAME;RESOURCE_LOCK" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} handpose::testing GTest::gtest GTest::gtest_main)
  handpose_set_warnings(${ARG_NAME})
  handpose_add_sanitizers(${ARG_NAME})
  # gtest_discover_tests passes a list of labels on as separate words (the second read as a property
  # name), so several labels become one, joined by "-": ctest's -L and -LE regular expressions match
  # each part (the sanitized run's label filters, scripts/run-sanitized-tests.sh).
  list(JOIN ARG_LABELS "-" labels)
  set(properties LABELS "${labels}")
  if(ARG_RESOURCE_LOCK)
    list(APPEND properties RESOURCE_LOCK ${ARG_RESOURCE_LOCK})
  endif()
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

function(handpose_add_fuzzer)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${ARG_NAME})
  if(HANDPOSE_FUZZ)
    add_executable(${ARG_NAME} ${ARG_SOURCES})
    target_link_options(${ARG_NAME} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz_replay.${ARG_NAME} COMMAND ${ARG_NAME} -runs=0 ${corpus})
  else()
    add_executable(${ARG_NAME} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/fuzz/replay_test.cc)
    target_link_libraries(${ARG_NAME} PRIVATE GTest::gtest GTest::gtest_main)
    target_compile_definitions(${ARG_NAME} PRIVATE HANDPOSE_FUZZ_CORPUS="${corpus}")
    add_test(NAME fuzz_replay.${ARG_NAME} COMMAND ${ARG_NAME})
  endif()
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS})
  handpose_set_warnings(${ARG_NAME})
  handpose_add_sanitizers(${ARG_NAME})
  set_tests_properties(fuzz_replay.${ARG_NAME} PROPERTIES LABELS fuzz)
endfunction()
