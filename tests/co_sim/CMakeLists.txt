bagflow_add_test(co_sim_test SOURCES outputs_test.cc engine_test.cc engine_parts_test.cc fault_injection_test.cc LIBS bagflow_co_sim nlohmann_json::nlohmann_json)
