bagflow_add_test(positive_test
  SOURCES matrix_csv_test.cc spectrum_test.cc cone_test.cc examples_test.cc random_systems_test.cc
          invariance_test.cc terminal_test.cc
  LIBS bagflow_positive bagflow_mpc bagflow_model)
