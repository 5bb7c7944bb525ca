# Tests live in tests/<layer>/; each folder has its own CMakeLists.txt calling bagflow_add_test.
# BAGFLOW_SOURCE_DIR lets tests find scenarios/, docs/ and the reference data in tests/data/.
add_library(bagflow_test_util STATIC common/test_util.cc)
bagflow_target_defaults(bagflow_test_util)
target_link_libraries(bagflow_test_util PUBLIC GTest::gtest)
target_compile_definitions(bagflow_test_util PRIVATE BAGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                     BAGFLOW_BINARY_DIR="${PROJECT_BINARY_DIR}")

function(bagflow_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  bagflow_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} bagflow_test_util GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE BAGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             BAGFLOW_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(dir core network solvers model positive sumo_bridge sumo_plant mpc co_sim studies apps fuzz layering)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
