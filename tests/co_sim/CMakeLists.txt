bagflow_add_test(co_sim_test SOURCES outputs_test.cc engine_test.cc engine_parts_test.cc sumo_plant_test.cc
                             sumo_link_plant_test.cc sumo_fleet_state_test.cc sumo_node_plant_stations_test.cc
                             LIBS bagflow_co_sim)
bagflow_add_test(bag_release_test SOURCES bag_release_test.cc LIBS bagflow_co_sim)
bagflow_add_test(sumo_demand_test SOURCES sumo_demand_test.cc LIBS bagflow_co_sim)
bagflow_add_test(sumo_faults_test SOURCES sumo_faults_test.cc LIBS bagflow_co_sim)
