bagflow_add_test(studies_test SOURCES compare_test.cc diagnose_test.cc density_models_test.cc run_pool_test.cc stress_test.cc sweep_test.cc travel_time_test.cc LIBS bagflow_studies)
