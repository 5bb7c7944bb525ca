# sumo_bridge: everything that touches libsumo or SUMO's files, in network terms (docs/architecture.md; docs/sumo-plant.md). libsumo is a
# PRIVATE dependency: its headers appear only in this folder's .cc files.
add_library(bagflow_sumo_bridge
  detectors.cc export.cc fleet.cc fleet_commands.cc gridlock.cc identification.cc libsumo_call.cc measurement.cc physics.cc sumo_files.cc
  replay.cc sumo_outputs.cc sumo_session.cc traversal.cc version.cc xml.cc
)
bagflow_target_defaults(bagflow_sumo_bridge)
target_link_libraries(bagflow_sumo_bridge PUBLIC bagflow_network bagflow_core PRIVATE SUMO::libsumocpp)
target_compile_definitions(bagflow_sumo_bridge PRIVATE BAGFLOW_NETCONVERT_PATH="${SUMO_NETCONVERT}")
