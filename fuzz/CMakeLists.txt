# fuzz: what the scenario fuzz target checks on one input (docs/testing.md, "Fuzzing"). The checks are a
# library of their own, built always, so that the normal suite runs them over the committed corpus; the
# libFuzzer executable is built only in a clang build configured with -DBAGFLOW_FUZZ=ON (scripts/fuzz.sh).
add_library(bagflow_fuzz_check scenario_check.cc)
bagflow_target_defaults(bagflow_fuzz_check)
target_link_libraries(bagflow_fuzz_check PUBLIC bagflow_core PRIVATE bagflow_sumo_bridge bagflow_model bagflow_network
                                         Eigen3::Eigen)
if(BAGFLOW_FUZZ)
  add_executable(bagflow_scenario_fuzz scenario_fuzz.cc)
  bagflow_target_defaults(bagflow_scenario_fuzz)
  target_link_libraries(bagflow_scenario_fuzz PRIVATE bagflow_fuzz_check)
  target_link_options(bagflow_scenario_fuzz PRIVATE -fsanitize=fuzzer)
endif()
