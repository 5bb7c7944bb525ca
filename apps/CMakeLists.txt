add_executable(bagflow main.cc cli_numbers.cc interrupt.cc run_command.cc validate_command.cc generate_command.cc export_sumo_command.cc reach_command.cc report_command.cc diagnose_command.cc
               synth_feedback_command.cc compare_command.cc travel_time_command.cc
               stress_command.cc calibrate_command.cc replay_command.cc sweep_command.cc synth_l2_command.cc two_level_study_command.cc)
bagflow_target_defaults(bagflow)
# The sweep's MPI work queue (apps/sweep_mpi.h): MPI's header in sweep_mpi.cc only, built when MPI is found.
# MPI is linked first: Ipopt's sequential MUMPS brings a stub MPI_Init, MPI_Comm_rank, MPI_Finalize and
# MPI_Wtime of its own (libmumps_common_seq), and the first library linked provides a symbol to the program.
if(MPI_CXX_FOUND)
  target_sources(bagflow PRIVATE sweep_mpi.cc)
  target_link_libraries(bagflow PRIVATE MPI::MPI_CXX)
  target_compile_definitions(bagflow PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)  # the C API only
else()
  target_sources(bagflow PRIVATE sweep_mpi_none.cc)
endif()
target_link_libraries(bagflow PRIVATE bagflow_studies bagflow_co_sim bagflow_network bagflow_sumo_bridge bagflow_positive bagflow_model bagflow_solvers
                                      bagflow_core CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
# `bagflow replay --check` plays a replay with the sumo CMake found (a name in PATH when it found none).
if(SUMO_BINARY)
  target_compile_definitions(bagflow PRIVATE BAGFLOW_SUMO_PATH="${SUMO_BINARY}")
else()
  target_compile_definitions(bagflow PRIVATE BAGFLOW_SUMO_PATH="sumo")
endif()
