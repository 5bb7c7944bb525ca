# The SUMO plants on their own (driven step by step by the mpc controllers), and whole runs on them through
# co_sim's RunScenario.
bagflow_add_test(sumo_plant_test
  SOURCES sumo_node_plant_test.cc sumo_node_plant_stations_test.cc sumo_link_plant_test.cc
    early_unloading_sumo_test.cc
  LIBS bagflow_sumo_plant bagflow_mpc)
bagflow_add_test(sumo_plant_parts_test SOURCES bag_release_test.cc sumo_plant_parts_test.cc LIBS bagflow_sumo_plant)
bagflow_add_test(sumo_plant_run_test
  SOURCES sumo_plant_runs_test.cc sumo_fleet_state_test.cc
  LIBS bagflow_co_sim)
bagflow_add_test(sumo_demand_test SOURCES sumo_demand_test.cc LIBS bagflow_co_sim)
bagflow_add_test(sumo_faults_test SOURCES sumo_faults_test.cc LIBS bagflow_co_sim)
