bagflow_add_test(network_test SOURCES scenario_loader_test.cc network_graph_test.cc validation_test.cc reliability_test.cc scenario_settings_test.cc
                 scenario_overrides_test.cc calibration_test.cc flight_schedule_test.cc
                 airport_generator_test.cc
                 LIBS bagflow_network)
