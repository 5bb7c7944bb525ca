cmake_minimum_required(VERSION 3.22)
project(bagflow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(BAGFLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BAGFLOW_BUILD_BENCH "Build bagflow-bench" ON)
# The libFuzzer target (fuzz/): clang, every target instrumented for coverage, ASan and UBSan.
option(BAGFLOW_FUZZ "Build the scenario fuzz target (clang)" OFF)
if(BAGFLOW_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

# Warnings for our own targets only.
function(bagflow_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# One library target per layer (docs/architecture.md). A layer folder without a CMakeLists.txt has no
# code yet and is skipped.
foreach(layer core network solvers model positive sumo_bridge sumo_plant mpc co_sim studies apps fuzz)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

if(BAGFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BAGFLOW_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
