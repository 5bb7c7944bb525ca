bagflow_add_test(mpc_test SOURCES node_lp_mpc_test.cc node_nlp_mpc_test.cc vertical_lp_mpc_test.cc
  early_unloading_test.cc operator_cost_test.cc LIBS bagflow_mpc bagflow_co_sim)
bagflow_add_test(l2_synthesis_test SOURCES l2_synthesis_test.cc LIBS bagflow_mpc)
bagflow_add_test(link_mpc_test SOURCES link_mpc_test.cc tube_mpc_test.cc LIBS bagflow_co_sim bagflow_mpc bagflow_model bagflow_network)
bagflow_add_test(two_level_test SOURCES two_level_test.cc LIBS bagflow_mpc bagflow_co_sim)
bagflow_add_test(l2_cli_test SOURCES l2_cli_test.cc LIBS bagflow_core nlohmann_json::nlohmann_json)
target_compile_definitions(l2_cli_test PRIVATE BAGFLOW_CLI="$<TARGET_FILE:bagflow>")
add_dependencies(l2_cli_test bagflow)
