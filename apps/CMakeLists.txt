add_executable(bagflow main.cc validate_command.cc export_sumo_command.cc)
bagflow_target_defaults(bagflow)
target_link_libraries(bagflow PRIVATE bagflow_network bagflow_sumo_bridge bagflow_solvers
                                      bagflow_core CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
