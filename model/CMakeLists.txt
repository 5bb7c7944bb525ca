file(GLOB MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(bagflow_model ${MODEL_SOURCES})
bagflow_target_defaults(bagflow_model)
target_link_libraries(bagflow_model PUBLIC bagflow_network bagflow_core Eigen3::Eigen)
