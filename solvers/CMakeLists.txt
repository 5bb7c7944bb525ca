add_library(bagflow_solvers lp_backend.cc clp_lp_backend.cc ipopt_nlp_backend.cc sdp_backend.cc sdpa_sdp_backend.cc)
bagflow_target_defaults(bagflow_solvers)
target_link_libraries(bagflow_solvers PUBLIC bagflow_core Eigen3::Eigen PRIVATE PkgConfig::CLP PkgConfig::IPOPT SDPA::sdpa)
