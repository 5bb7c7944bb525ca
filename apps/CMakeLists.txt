add_executable(bagflow main.cc cli_numbers.cc interrupt.cc run_command.cc validate_command.cc export_sumo_command.cc reach_command.cc report_command.cc diagnose_command.cc
               synth_feedback_command.cc compare_command.cc travel_time_command.cc
               stress_command.cc calibrate_command.cc synth_l2_command.cc two_level_study_command.cc)
bagflow_target_defaults(bagflow)
target_link_libraries(bagflow PRIVATE bagflow_studies bagflow_co_sim bagflow_network bagflow_sumo_bridge bagflow_positive bagflow_model bagflow_solvers
                                      bagflow_core CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
