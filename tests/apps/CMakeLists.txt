bagflow_add_test(cli_test SOURCES cli_test.cc generate_cli_test.cc calibrate_cli_test.cc export_sumo_cli_test.cc travel_time_cli_test.cc stress_cli_test.cc replay_cli_test.cc signal_cli_test.cc sweep_cli_test.cc LIBS bagflow_core nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE BAGFLOW_CLI="$<TARGET_FILE:bagflow>")
add_dependencies(cli_test bagflow)
# The sweep under mpirun: only when the MPI work queue is built and a launcher is there.
if(MPI_CXX_FOUND AND BAGFLOW_MPIRUN)
  bagflow_add_test(sweep_mpi_test SOURCES sweep_mpi_test.cc LIBS bagflow_core)
  target_compile_definitions(sweep_mpi_test PRIVATE BAGFLOW_CLI="$<TARGET_FILE:bagflow>"
                                                    BAGFLOW_MPIRUN="${BAGFLOW_MPIRUN}")
  add_dependencies(sweep_mpi_test bagflow)
endif()
