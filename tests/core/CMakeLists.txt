bagflow_add_test(core_test SOURCES steps_test.cc error_test.cc process_test.cc gnuplot_test.cc sha256_test.cc LIBS bagflow_core)
