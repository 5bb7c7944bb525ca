# bagflow-bench: timing figures, never asserted in tests (docs/outputs.md).
add_executable(bagflow-bench bench_main.cc bench.cc plant_bench.cc lp_mpc_bench.cc
                             synth_feedback_bench.cc tb_mpc_bench.cc sumo_bench.cc)
bagflow_target_defaults(bagflow-bench)
target_link_libraries(bagflow-bench PRIVATE bagflow_co_sim bagflow_mpc bagflow_positive bagflow_model bagflow_network bagflow_core CLI11::CLI11
                                            nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(bagflow-bench PRIVATE BAGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 BAGFLOW_BINARY_DIR="${PROJECT_BINARY_DIR}")
