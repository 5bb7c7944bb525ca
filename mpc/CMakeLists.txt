file(GLOB MPC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(bagflow_mpc ${MPC_SOURCES})
bagflow_target_defaults(bagflow_mpc)
target_link_libraries(bagflow_mpc PUBLIC bagflow_model bagflow_positive bagflow_solvers bagflow_network bagflow_core Eigen3::Eigen)
