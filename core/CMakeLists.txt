add_library(bagflow_core csv.cc error.cc log.cc process.cc steps.cc)
bagflow_target_defaults(bagflow_core)
target_link_libraries(bagflow_core PUBLIC fmt::fmt Eigen3::Eigen)
