bagflow_add_test(cli_test SOURCES cli_test.cc calibrate_cli_test.cc export_sumo_cli_test.cc travel_time_cli_test.cc stress_cli_test.cc replay_cli_test.cc LIBS bagflow_core nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE BAGFLOW_CLI="$<TARGET_FILE:bagflow>")
add_dependencies(cli_test bagflow)
