# sumo_plant: the SUMO plants (docs/sumo-plant.md) — the model views' Plant on the fleet that sumo_bridge
# drives through libsumo. Beside mpc on its floor: the two never see each other (docs/architecture.md).
add_library(bagflow_sumo_plant
  bag_ledger.cc bag_release.cc detector_outputs.cc handling_servers.cc sumo_plant_base.cc
  sumo_node_plant.cc sumo_node_plant_observe.cc sumo_link_plant.cc
)
bagflow_target_defaults(bagflow_sumo_plant)
target_link_libraries(bagflow_sumo_plant PUBLIC bagflow_model bagflow_sumo_bridge bagflow_network bagflow_core
                                                fmt::fmt)
