bagflow_add_test(mpc_test SOURCES node_lp_mpc_test.cc node_nlp_mpc_test.cc compare_test.cc vertical_lp_mpc_test.cc LIBS bagflow_mpc bagflow_co_sim)
