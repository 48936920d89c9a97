cmake_minimum_required(VERSION 3.18)
project(stridemap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(STRIDEMAP_BUILD_TESTS "Build the test suite" ON)
option(STRIDEMAP_BUILD_BENCH "Build the benchmarks" ON)
# Sanitized build (.ci/run-sanitized, clang): e.g. -DSTRIDEMAP_SANITIZE=address,undefined. Applies to
# everything built here; the Debian libraries (Ceres, glog, SUNDIALS, yaml-cpp) stay uninstrumented.
set(STRIDEMAP_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (empty: none)")
# libFuzzer targets in tests/fuzz (clang only; usually together with STRIDEMAP_SANITIZE).
option(STRIDEMAP_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(STRIDEMAP_SANITIZE)
  # -O1 -g1 keeps the instrumented build of return_map.cpp affordable; no recovery so UBSan fails the test.
  add_compile_options(-fsanitize=${STRIDEMAP_SANITIZE} -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=${STRIDEMAP_SANITIZE})
  if(STRIDEMAP_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
if(STRIDEMAP_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STRIDEMAP_FUZZ needs clang (libFuzzer)")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_library(stridemap
  src/model/biped3d.cpp
  src/model/compass_gait.cpp
  src/model/simplest_walker.cpp
  src/model/rimless_wheel.cpp
  src/control/spline_roll.cpp
  src/hybrid/cvodes_integrator.cpp
  src/hybrid/biped3d_system.cpp
  src/hybrid/planar_systems.cpp
  src/config/registry.cpp
  src/config/config.cpp
  src/config/keys.cpp
  src/registered_keys.cpp
  src/scenario/scenario.cpp
  src/scenario/model_options.cpp
  src/scenario/models.cpp
  src/scenario/model_setup.cpp
  src/scenario/control_options.cpp
  src/scenario/integrator_options.cpp
  src/returnmap/return_map.cpp
  src/returnmap/compute_budget.cpp
  src/fixedpoint/fixed_point.cpp
  src/fixedpoint/limit_cycle.cpp
  src/fixedpoint/design.cpp
  src/floquet/floquet.cpp
  src/report/stability_report.cpp
  src/parallel/hash.cpp
  src/parallel/seeds.cpp
  src/parallel/work_list.cpp
  src/parallel/journal.cpp
  src/parallel/journalled_run.cpp
  src/robustness/disturbance.cpp
  src/robustness/walker.cpp
  src/robustness/measures.cpp
  src/robustness/measure_options.cpp
  src/robustness/gsn.cpp
  src/robustness/mfpt/mfpt.cpp
  src/robustness/mfpt/mfpt_options.cpp
  src/robustness/mfpt/mfpt_result.cpp
  src/robustness/mfpt/terrain_bins.cpp
  src/robustness/mfpt/monte_carlo.cpp
  src/robustness/mfpt/sampled_chain.cpp
  src/robustness/mfpt/chain_solve.cpp
  src/robustness/along.cpp
  src/diagrams/diagrams.cpp
  src/diagrams/bifurcation_curves.cpp
  src/continuation/parametric_map.cpp
  src/continuation/branch.cpp
  src/continuation/continuation.cpp
  src/continuation/branch_switching.cpp
)
add_library(stridemap::stridemap ALIAS stridemap)
target_include_directories(stridemap PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(stridemap PUBLIC Eigen3::Eigen SUNDIALS::cvodes_shared SUNDIALS::arkode_shared Ceres::ceres nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE yaml-cpp)
target_compile_options(stridemap PRIVATE -Wall -Wextra)

# The subcommands (each registers itself on the CLI::App) and their output helpers; apps/stridemap.cpp
# holds main. The CLI fuzz target (tests/fuzz) compiles the same list.
set(STRIDEMAP_COMMAND_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_model.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_simulate.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_analyze.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_design.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_robustness.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_diagrams.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_continue.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_keys.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_output.cpp)
add_executable(stridemap_cli apps/stridemap.cpp ${STRIDEMAP_COMMAND_SOURCES})
set_target_properties(stridemap_cli PROPERTIES OUTPUT_NAME stridemap)
target_link_libraries(stridemap_cli PRIVATE stridemap nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_options(stridemap_cli PRIVATE -Wall -Wextra)
target_compile_definitions(stridemap_cli PRIVATE STRIDEMAP_ANALYSIS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/analysis")
# `stridemap robustness` across MPI ranks (OpenMPI from Debian); the library itself knows no MPI.
find_package(MPI COMPONENTS CXX QUIET)
include(CMakeDependentOption)
cmake_dependent_option(STRIDEMAP_WITH_MPI "Run stridemap robustness under mpirun" ON "MPI_CXX_FOUND" OFF)
if(STRIDEMAP_WITH_MPI)
  target_link_libraries(stridemap_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(stridemap_cli PRIVATE STRIDEMAP_HAVE_MPI)
endif()

include(GNUInstallDirs)
install(TARGETS stridemap EXPORT stridemapTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS stridemap_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/stridemap DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT stridemapTargets NAMESPACE stridemap:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stridemap)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/stridemapConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/stridemapConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stridemap)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/stridemapConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stridemapConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/stridemapConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stridemap)

if(STRIDEMAP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_stride_map bench/bench_stride_map.cpp)
  target_link_libraries(bench_stride_map PRIVATE stridemap benchmark::benchmark)
  target_compile_definitions(bench_stride_map PRIVATE STRIDEMAP_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_executable(bench_derived bench/bench_derived.cpp)
  target_link_libraries(bench_derived PRIVATE stridemap benchmark::benchmark)
  target_compile_definitions(bench_derived PRIVATE STRIDEMAP_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_executable(bench_robustness bench/bench_robustness.cpp)
  target_link_libraries(bench_robustness PRIVATE stridemap benchmark::benchmark)
  target_compile_definitions(bench_robustness PRIVATE STRIDEMAP_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endif()

if(STRIDEMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
