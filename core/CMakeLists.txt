# The git commit of the build (core/build_info.h): a header regenerated at every build, rewritten only when
# the commit changes.
set(BAGFLOW_GIT_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/bagflow_git_commit.h)
add_custom_target(bagflow_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${BAGFLOW_GIT_COMMIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${BAGFLOW_GIT_COMMIT_HEADER}
  COMMENT "git commit of the build"
  VERBATIM)

add_library(bagflow_core build_info.cc csv.cc error.cc files.cc gnuplot.cc log.cc process.cc sha256.cc steps.cc)
bagflow_target_defaults(bagflow_core)
add_dependencies(bagflow_core bagflow_git_commit)
target_include_directories(bagflow_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(bagflow_core PUBLIC fmt::fmt Eigen3::Eigen)
