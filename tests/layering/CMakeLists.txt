bagflow_add_test(layering_test SOURCES layering_test.cc format_test.cc LIBS bagflow_core)
