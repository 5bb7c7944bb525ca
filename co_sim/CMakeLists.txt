add_library(bagflow_co_sim
  run_result.cc cumulative_curves.cc outputs.cc plots.cc provenance.cc
  # engine sources (lead)
  engine.cc run.cc predictions.cc
  assemble_node.cc assemble_link.cc assemble_vertical.cc
)
bagflow_target_defaults(bagflow_co_sim)
target_link_libraries(bagflow_co_sim PUBLIC bagflow_mpc bagflow_sumo_plant bagflow_model bagflow_solvers bagflow_network bagflow_core
                                            nlohmann_json::nlohmann_json fmt::fmt)
