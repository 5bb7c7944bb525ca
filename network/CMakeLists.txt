add_library(bagflow_network scenario.cc airport_generator.cc airport_layout.cc calibration.cc flight_schedule.cc scenario_bounds.cc scenario_loader.cc calibration_loader.cc yaml_reading.cc scenario_overrides.cc scenario_validation.cc network_graph.cc)
bagflow_target_defaults(bagflow_network)
target_link_libraries(bagflow_network PUBLIC bagflow_core PRIVATE yaml-cpp Boost::headers)
