bagflow_add_test(sumo_bridge_test
  SOURCES detectors_test.cc export_test.cc fleet_test.cc identification_test.cc measurement_test.cc physics_test.cc replay_test.cc sumo_session_test.cc test_util.cc traversal_test.cc
  LIBS bagflow_sumo_bridge)
