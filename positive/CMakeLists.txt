add_library(bagflow_positive matrix_csv.cc spectrum.cc cone.cc reachability.cc targets.cc report.cc invariance.cc terminal.cc)
bagflow_target_defaults(bagflow_positive)
target_link_libraries(bagflow_positive PUBLIC bagflow_solvers bagflow_core PRIVATE nlohmann_json::nlohmann_json)
