add_library(bagflow_co_sim
  run_result.cc outputs.cc plots.cc provenance.cc
  # engine sources (lead)
  engine.cc run.cc
  assemble_node.cc assemble_link.cc assemble_vertical.cc
  bag_release.cc sumo_plant_base.cc sumo_plant.cc sumo_plant_measure.cc sumo_link_plant.cc
)
bagflow_target_defaults(bagflow_co_sim)
target_link_libraries(bagflow_co_sim PUBLIC bagflow_mpc bagflow_model bagflow_sumo_bridge bagflow_network bagflow_core
                                            nlohmann_json::nlohmann_json fmt::fmt)
