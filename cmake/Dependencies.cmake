# Third-party dependencies, all from Debian 12 packages (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Graph is header-only
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# SDPA (C10's SDP solver): Debian's libsdpa-dev ships only a static libsdpa.a and its headers, with no CMake
# or pkg-config file; it needs MUMPS (sequential), LAPACK and BLAS, which we take as shared libraries. The
# imported target SDPA::sdpa carries all of it; only solvers/ links it.
find_library(SDPA_LIBRARY NAMES libsdpa.a sdpa REQUIRED)
find_path(SDPA_INCLUDE_DIR sdpa_call.h REQUIRED)
find_library(SDPA_DMUMPS_LIBRARY NAMES dmumps_seq REQUIRED)
find_library(SDPA_MUMPS_COMMON_LIBRARY NAMES mumps_common_seq REQUIRED)
find_package(LAPACK REQUIRED)
if(NOT TARGET SDPA::sdpa)
  add_library(SDPA::sdpa STATIC IMPORTED)
  set_target_properties(SDPA::sdpa PROPERTIES
    IMPORTED_LOCATION "${SDPA_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SDPA_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SDPA_DMUMPS_LIBRARY};${SDPA_MUMPS_COMMON_LIBRARY};${LAPACK_LIBRARIES};pthread")
endif()

# SUMO: Debian's sumo 1.15 package ships libsumocpp.so and the headers but no CMake config, so we look for a
# config first (newer SUMO builds install one) and otherwise define the same imported target ourselves.
find_package(SUMO CONFIG QUIET PATHS /usr/share/sumo/cmake)
if(NOT TARGET SUMO::libsumocpp)
  find_library(SUMO_LIBSUMOCPP libsumocpp.so NAMES sumocpp REQUIRED)
  find_path(SUMO_INCLUDE_DIR libsumo/Simulation.h REQUIRED)
  add_library(SUMO::libsumocpp SHARED IMPORTED)
  set_target_properties(SUMO::libsumocpp PROPERTIES
    IMPORTED_LOCATION "${SUMO_LIBSUMOCPP}"
    INTERFACE_INCLUDE_DIRECTORIES "${SUMO_INCLUDE_DIR}")
endif()
find_program(SUMO_NETCONVERT netconvert REQUIRED)
find_program(SUMO_BINARY sumo)

# MPI (OpenMPI from Debian) for `bagflow sweep` over the ranks of a job (docs/sweeps.md): optional; a build
# without it runs sweeps locally and says so when started under mpirun with more than one rank.
option(BAGFLOW_WITH_MPI "build bagflow sweep's MPI work queue when MPI is found" ON)
if(BAGFLOW_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
find_program(BAGFLOW_MPIRUN NAMES mpirun mpiexec)

if(BAGFLOW_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(BAGFLOW_BUILD_BENCH)
  find_package(benchmark QUIET)
endif()
