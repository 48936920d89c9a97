cmake_minimum_required(VERSION 3.18)
project(stridemap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)  # a launcher given by hand wins
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Nothing here reads errno after a math function, so sin, cos and sqrt may be treated as pure: the
# compiler then computes the trigonometry a vector field shares between M, C and g once instead of once
# per term (the same values, bit for bit). Applies to everything built here, not to users' builds.
add_compile_options(-fno-math-errno)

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
  src/model/kneed_walker.cpp
  src/control/biped3d_terms.cpp
  src/control/pd_reference.cpp
  src/control/spline_roll.cpp
  src/hybrid/cvodes_integrator.cpp
  src/hybrid/biped3d_system.cpp
  src/hybrid/planar_systems.cpp
  src/hybrid/registered_simulators_biped3d.cpp
  src/hybrid/registered_simulators_planar.cpp
  src/hybrid/registered_simulators_derived.cpp
  src/config/registry.cpp
  src/config/config.cpp
  src/config/keys.cpp
  src/registered_keys.cpp
  src/scenario/scenario.cpp
  src/scenario/system_commands.cpp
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
  src/report/walk_report.cpp
  src/report/design_report.cpp
  src/report/gait_animation.cpp
  src/report/column_units.cpp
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
  src/robustness/robustness_run.cpp
  src/diagrams/diagrams.cpp
  src/diagrams/bifurcation_curves.cpp
  src/diagrams/bifurcation_row_exchange.cpp
  src/continuation/parametric_map.cpp
  src/continuation/branch.cpp
  src/continuation/continuation.cpp
  src/continuation/branch_switching.cpp
  src/continuation/two_parameter_map.cpp
  src/continuation/normal_forms.cpp
  src/continuation/bifurcation_curve.cpp
  src/continuation/branch_run.cpp
)
add_library(stridemap::stridemap ALIAS stridemap)
target_include_directories(stridemap PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Process start (issue 18 part 3): every shared library costs the dynamic loader at each start, also of
# `stridemap --version`. Debian ships SUNDIALS, yaml-cpp, SuiteSparse and ATLAS's LAPACK also as
# archives, compiled position-independent for executables (not for shared objects: the Python module
# keeps the shared libraries), so executables that link the library take the archives: each choice below
# is $<IF:exe,archive,shared library>, evaluated for the target that links (docs/results.md, "Process
# start"). For other executables glog, gflags and libunwind stay shared; the stridemap program takes
# glog and gflags as archives too (below), with libgcc's unwinder kept ahead of libunwind, or every C++
# throw unwinds through libunwind's slower one.
option(STRIDEMAP_STATIC_DEPS "Executables take SUNDIALS, yaml-cpp, SuiteSparse and LAPACK as archives" ON)
set(alone "$<BOOL:$<TARGET_PROPERTY:STRIDEMAP_STANDALONE>>")  # true while linking the stridemap program
set(STRIDEMAP_RUNTIME_ARCHIVES "")
set(STRIDEMAP_SUNDIALS SUNDIALS::cvodes_shared SUNDIALS::arkode_shared)
set(STRIDEMAP_YAML yaml-cpp)
find_library(STRIDEMAP_YAML_STATIC NAMES libyaml-cpp.a)
if(STRIDEMAP_STATIC_DEPS AND TARGET SUNDIALS::cvodes_static AND TARGET SUNDIALS::arkode_static AND STRIDEMAP_YAML_STATIC)
  set(exe "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
  set(STRIDEMAP_SUNDIALS "$<IF:${exe},SUNDIALS::cvodes_static,SUNDIALS::cvodes_shared>"
                         "$<IF:${exe},SUNDIALS::arkode_static,SUNDIALS::arkode_shared>")
  set(STRIDEMAP_YAML "$<IF:${exe},${STRIDEMAP_YAML_STATIC},yaml-cpp>")
  # Ceres's link interface: SuiteSparse's imported targets and LAPACK's paths, each by its archive;
  # the archives' own dependencies (SuiteSparse's small libraries, ATLAS's BLAS, the Fortran runtime,
  # METIS, shared only, and OpenMP) appended. Left as it is when an archive is missing.
  set(archives_found ON)
  foreach(n cholmod spqr cxsparse amd camd colamd ccolamd suitesparseconfig lapack blas f77blas cblas atlas)
    find_library(STRIDEMAP_${n}_A NAMES lib${n}.a)
    if(NOT STRIDEMAP_${n}_A)
      set(archives_found OFF)
    endif()
  endforeach()
  find_library(STRIDEMAP_METIS NAMES metis libmetis.so.5)
  # The stridemap program alone (target property STRIDEMAP_STANDALONE) also takes the C++ runtime,
  # libgcc, the Fortran runtime, OpenMP, glog and gflags as archives: each shared library costs its
  # start (libstdc++ alone 1.4 ms of an idle machine's 2.9 ms for a hello world), and these are all of
  # them but METIS (no archive), libunwind (its archive is not position-independent), libm and libc;
  # those two are then not loaded at start either: apps/start_libraries.cpp opens METIS on its first
  # call and serves glog's four libunwind calls by libgcc's unwinder. Tests, benchmarks and a user's
  # programs keep the shared runtimes and both libraries. Not in a sanitized build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT STRIDEMAP_SANITIZE)
    set(found ON)
    foreach(n gfortran quadmath gomp gcc_eh)  # the compiler's own archives
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${n}.a OUTPUT_VARIABLE rt_${n}
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(NOT IS_ABSOLUTE "${rt_${n}}" OR NOT EXISTS "${rt_${n}}")
        set(found OFF)
      endif()
    endforeach()
    find_library(STRIDEMAP_GLOG_A NAMES libglog.a)
    find_library(STRIDEMAP_GFLAGS_A NAMES libgflags.a)
    if(found AND STRIDEMAP_GLOG_A AND STRIDEMAP_GFLAGS_A)
      set(STRIDEMAP_RUNTIME_ARCHIVES ${rt_gfortran} ${rt_quadmath} ${rt_gomp} ${STRIDEMAP_GLOG_A}
                                     ${STRIDEMAP_GFLAGS_A} ${rt_gcc_eh})
    endif()
  endif()
  get_target_property(ceres_deps Ceres::ceres INTERFACE_LINK_LIBRARIES)
  if(archives_found AND STRIDEMAP_METIS)
    set(deps "")
    foreach(d IN LISTS ceres_deps)
      set(r "${d}")
      foreach(pair "SuiteSparse::CHOLMOD=cholmod" "SuiteSparse::SPQR=spqr" "CXSparse::CXSparse=cxsparse")
        string(REPLACE "=" ";" kv "${pair}")
        list(GET kv 0 t)
        list(GET kv 1 n)
        if(d STREQUAL "$<LINK_ONLY:${t}>")
          set(r "$<LINK_ONLY:$<IF:${exe},${STRIDEMAP_${n}_A},${t}>>")
        endif()
      endforeach()
      foreach(n lapack blas f77blas atlas)
        if(d MATCHES "/lib${n}[.]so")
          set(r "$<IF:${exe},${STRIDEMAP_${n}_A},${d}>")
        endif()
      endforeach()
      if(STRIDEMAP_RUNTIME_ARCHIVES AND (d STREQUAL "glog::glog" OR d STREQUAL "gflags"))
        set(r "$<$<NOT:${alone}>:${d}>")  # the program takes the archives, appended below
      endif()
      list(APPEND deps "${r}")
    endforeach()
    foreach(extra ${STRIDEMAP_amd_A} ${STRIDEMAP_camd_A} ${STRIDEMAP_colamd_A} ${STRIDEMAP_ccolamd_A}
                  ${STRIDEMAP_suitesparseconfig_A} ${STRIDEMAP_lapack_A} ${STRIDEMAP_f77blas_A} ${STRIDEMAP_cblas_A}
                  ${STRIDEMAP_atlas_A})
      list(APPEND deps "$<${exe}:${extra}>")
    endforeach()
    set(shared_runtimes "${exe}")  # the executables that take the shared Fortran runtime and OpenMP
    if(STRIDEMAP_RUNTIME_ARCHIVES)
      set(shared_runtimes "$<AND:${exe},$<NOT:${alone}>>")
    endif()
    list(APPEND deps "$<${shared_runtimes}:gfortran>" "$<${shared_runtimes}:gomp>")
    if(STRIDEMAP_RUNTIME_ARCHIVES)
      # glog's archive before libgcc_eh's: libgcc's unwinder (one object defining every _Unwind_*
      # function) takes them all, for C++ throws and for glog's stack trace (see above)
      foreach(a ${STRIDEMAP_RUNTIME_ARCHIVES})
        list(APPEND deps "$<${alone}:${a}>")
      endforeach()
    endif()
    set(metis_linked "${exe}")  # the program opens METIS itself (apps/start_libraries.cpp)
    if(STRIDEMAP_RUNTIME_ARCHIVES)
      set(metis_linked "$<AND:${exe},$<NOT:${alone}>>")
      set(STRIDEMAP_START_LIBRARIES ON)
    endif()
    list(APPEND deps "$<${metis_linked}:${STRIDEMAP_METIS}>" "$<${exe}:rt>")
    set(STRIDEMAP_STANDALONE_LINK_OPTIONS "$<${alone}:-static-libstdc++;-static-libgcc>")
    set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${deps}")
  endif()
endif()
target_link_libraries(stridemap PUBLIC Eigen3::Eigen ${STRIDEMAP_SUNDIALS} Ceres::ceres nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE ${STRIDEMAP_YAML})
target_compile_options(stridemap PRIVATE -Wall -Wextra)

# The subcommands (each registers itself on the CLI::App) and their output helpers; apps/run_cli.cpp
# runs them (stridemap::run_cli, include/stridemap/cli.hpp), apps/main.cpp is the program's main. The
# CLI fuzz target (tests/fuzz) links them as the stridemap_commands library below.
set(STRIDEMAP_COMMAND_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_model.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_simulate.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_analyze.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_design.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_robustness.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_diagrams.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_continue.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_curve.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_keys.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands_report.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_output.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/mpi_session.cpp)
# Generated headers of the command: the report page's script and style (apps/report/, embedded as
# string constants) and the version from git describe (provenance of every output file).
set(STRIDEMAP_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(STRIDEMAP_REPORT_ASSETS ${CMAKE_CURRENT_SOURCE_DIR}/apps/report/report.css ${CMAKE_CURRENT_SOURCE_DIR}/apps/report/report.js)
add_custom_command(OUTPUT ${STRIDEMAP_GENERATED_DIR}/report_assets.hpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${STRIDEMAP_GENERATED_DIR}/report_assets.hpp "-DNAMES=kReportCss$<SEMICOLON>kReportJs"
          "-DFILES=${CMAKE_CURRENT_SOURCE_DIR}/apps/report/report.css$<SEMICOLON>${CMAKE_CURRENT_SOURCE_DIR}/apps/report/report.js"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${STRIDEMAP_REPORT_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake VERBATIM)
add_custom_target(stridemap_version BYPRODUCTS ${STRIDEMAP_GENERATED_DIR}/version.hpp
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${STRIDEMAP_GENERATED_DIR}/version.hpp
          -DFALLBACK=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_version.cmake VERBATIM)
add_custom_target(stridemap_generated DEPENDS ${STRIDEMAP_GENERATED_DIR}/report_assets.hpp stridemap_version)
# The command line as a library (stridemap::cli, installed): a user's program registers its own walker
# and calls stridemap::run_cli (docs/own_walker.md); the stridemap program is apps/main.cpp over it.
add_library(stridemap_commands STATIC apps/run_cli.cpp ${STRIDEMAP_COMMAND_SOURCES})
add_library(stridemap::cli ALIAS stridemap_commands)
set_target_properties(stridemap_commands PROPERTIES EXPORT_NAME cli)
add_dependencies(stridemap_commands stridemap_generated)
target_include_directories(stridemap_commands PRIVATE ${STRIDEMAP_GENERATED_DIR})
set(commands_glog glog::glog)
if(STRIDEMAP_RUNTIME_ARCHIVES)
  set(commands_glog "$<$<NOT:${alone}>:glog::glog>")  # the program has glog's archive (above)
endif()
target_link_libraries(stridemap_commands PUBLIC stridemap PRIVATE nlohmann_json::nlohmann_json CLI11::CLI11
                      ${commands_glog})
target_compile_options(stridemap_commands PRIVATE -Wall -Wextra)
if(STRIDEMAP_FUZZ)
  # coverage for tests/fuzz/fuzz_cli_args, which links this library rather than compiling it again
  target_compile_options(stridemap_commands PRIVATE -fsanitize=fuzzer-no-link)
endif()
add_executable(stridemap_cli apps/main.cpp)
set_target_properties(stridemap_cli PROPERTIES OUTPUT_NAME stridemap)
target_link_libraries(stridemap_cli PRIVATE stridemap_commands)
target_compile_options(stridemap_cli PRIVATE -Wall -Wextra)
# --plot's scripts: installed under DATADIR/stridemap/analysis, found from the installed command by
# this path relative to its own folder; a command in the build tree uses the source tree's.
include(GNUInstallDirs)
file(RELATIVE_PATH STRIDEMAP_ANALYSIS_FROM_BIN /p/${CMAKE_INSTALL_BINDIR} /p/${CMAKE_INSTALL_DATADIR}/stridemap/analysis)
target_compile_definitions(stridemap_commands PRIVATE STRIDEMAP_ANALYSIS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/analysis"
                           STRIDEMAP_ANALYSIS_FROM_BIN="${STRIDEMAP_ANALYSIS_FROM_BIN}")
# The grid commands (stability-map, orbit-diagram, robustness) across MPI ranks (OpenMPI from Debian).
# The library knows no MPI, nor does the command's executable: the few MPI calls are in a module,
# libstridemap_mpi.so, that apps/mpi_session.cpp dlopens only under mpirun (OpenMPI's libraries
# would otherwise be most of every process start). Found next to the executable, or in the libdir.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only: no libmpi_cxx
find_package(MPI COMPONENTS CXX QUIET)
include(CMakeDependentOption)
cmake_dependent_option(STRIDEMAP_WITH_MPI "Run the grid commands under mpirun" ON "MPI_CXX_FOUND" OFF)
file(RELATIVE_PATH STRIDEMAP_MPI_FROM_BIN /p/${CMAKE_INSTALL_BINDIR} /p/${CMAKE_INSTALL_LIBDIR})
target_compile_definitions(stridemap_commands PRIVATE STRIDEMAP_MPI_FROM_BIN="${STRIDEMAP_MPI_FROM_BIN}")
target_link_libraries(stridemap_commands PUBLIC ${CMAKE_DL_LIBS})
if(STRIDEMAP_WITH_MPI)
  add_library(stridemap_mpi MODULE apps/mpi_module.cpp)
  target_link_libraries(stridemap_mpi PRIVATE MPI::MPI_CXX)
  set_target_properties(stridemap_mpi PROPERTIES PREFIX lib LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_dependencies(stridemap_commands stridemap_mpi)
  install(TARGETS stridemap_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
# Only the libraries a symbol is taken from are loaded at start; the runtimes as archives (above).
target_link_options(stridemap_cli PRIVATE -Wl,--as-needed ${STRIDEMAP_STANDALONE_LINK_OPTIONS})
# The program as a position-dependent executable: a PIE's loader writes its 7,300 relative relocations
# (vtables, function tables of every archive above) into 20 pages at each start, 0.5 ms of a 3.2 ms
# `--version` (docs/results.md). What that gives up is address randomisation of the program's own
# code and data (libc, the heap and the stack stay randomised); it reads the user's own files and
# serves no one else. ON restores Debian's default. The library, the tests and the Python module are
# unaffected. Not in a sanitized build.
option(STRIDEMAP_PIE "Link the stridemap program as a position-independent executable" OFF)
if(NOT STRIDEMAP_PIE AND NOT STRIDEMAP_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_link_options(stridemap_cli PRIVATE -no-pie)
endif()
set_target_properties(stridemap_cli PROPERTIES STRIDEMAP_STANDALONE ON)
if(STRIDEMAP_START_LIBRARIES)
  target_sources(stridemap_cli PRIVATE apps/start_libraries.cpp)
endif()

# The Python module (python/): built when pybind11 is found (.ci/install-deps installs it). Its
# shared object links the static library, which is then compiled position-independent. Not in a
# sanitized build: an instrumented module would need the sanitizer runtime preloaded into python3.
# Debian's /usr/bin/python3 (its numpy and pytest), not whichever python3 is first on the PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND NOT STRIDEMAP_SANITIZE)
  set_target_properties(stridemap PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()

install(TARGETS stridemap stridemap_commands EXPORT stridemapTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS stridemap_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY analysis/ DESTINATION ${CMAKE_INSTALL_DATADIR}/stridemap/analysis FILES_MATCHING PATTERN "*.py")
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/stridemap/data)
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
  add_executable(bench_planar bench/bench_planar.cpp)
  target_link_libraries(bench_planar PRIVATE stridemap benchmark::benchmark)
  target_compile_definitions(bench_planar PRIVATE STRIDEMAP_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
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
