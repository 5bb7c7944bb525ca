# studies: what runs or analyses many runs (docs/architecture.md): compare, the travel-time study, the
# two-level study, the feedback synthesis report, sweeps. Above co_sim, below apps.
add_library(bagflow_studies compare.cc diagnose.cc density_models.cc run_pool.cc stress.cc sweep.cc sweep_file.cc synth_feedback.cc travel_time.cc travel_time_experiments.cc
                            two_level_study.cc)
bagflow_target_defaults(bagflow_studies)
target_link_libraries(bagflow_studies PUBLIC bagflow_co_sim bagflow_mpc bagflow_positive bagflow_model bagflow_sumo_bridge bagflow_network
                                             bagflow_core nlohmann_json::nlohmann_json fmt::fmt)
