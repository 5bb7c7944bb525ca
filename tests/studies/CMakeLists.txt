bagflow_add_test(studies_test SOURCES compare_test.cc travel_time_test.cc LIBS bagflow_studies)
