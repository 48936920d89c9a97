find_package(GTest REQUIRED)
add_executable(stridemap_tests
  test_biped3d.cpp
  test_compass_simplest.cpp
  test_derived_models.cpp
  test_rimless_wheel.cpp
  test_kneed_walker.cpp
  test_physics_suite.cpp
  test_impact.cpp
  test_simulation.cpp
  test_adams_integrator.cpp
  test_inline_jacobian.cpp
  test_config.cpp
  test_return_map.cpp
  test_multiple_shooting.cpp
  test_data_configs.cpp
  test_diagrams.cpp
  test_continuation.cpp
  test_bifurcation_curve.cpp
  test_bifurcation_curves.cpp
  test_parallel.cpp
  test_report.cpp
)
target_link_libraries(stridemap_tests PRIVATE stridemap GTest::gtest_main)
target_compile_definitions(stridemap_tests PRIVATE STRIDEMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STRIDEMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
include(GoogleTest)
gtest_discover_tests(stridemap_tests DISCOVERY_TIMEOUT 60)

# The controller interface (issue 17 part 2): its own small binary, so that changing a controller
# rebuilds one test file.
add_executable(stridemap_control_tests test_controllers.cpp)
target_link_libraries(stridemap_control_tests PRIVATE stridemap GTest::gtest_main)
gtest_discover_tests(stridemap_control_tests DISCOVERY_TIMEOUT 60)

# The program's own METIS opener and libunwind calls (apps/start_libraries.cpp), linked as in the
# program: without libmetis and libunwind.
if(STRIDEMAP_START_LIBRARIES)
  add_executable(stridemap_start_libraries_tests test_start_libraries.cpp ${PROJECT_SOURCE_DIR}/apps/start_libraries.cpp)
  target_link_libraries(stridemap_start_libraries_tests PRIVATE GTest::gtest_main ${CMAKE_DL_LIBS})
  gtest_discover_tests(stridemap_start_libraries_tests DISCOVERY_TIMEOUT 60)
endif()

# The command line as a user meets it (help, JSON keys, bad input, labelled failures).
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR}/data)
# Bad command-line values and unsafe outputs: exit 2 naming the cause, nothing written (issue 16).
add_test(NAME bad_input_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.sh $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR}/data)
# Compute budget, thread start and write failures, degenerate cycles (issue 16 part 4).
set(faults_build "")
if(STRIDEMAP_SANITIZE)
  set(faults_build sanitized)  # skips the address-space limit case: a sanitized build reserves terabytes
endif()
add_test(NAME faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.sh $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR}/data
                          ${faults_build})
add_test(NAME plots COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plots_test.sh $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR})
# `stridemap report` pages in headless Chromium (Debian chromium, .ci/install-deps): no console errors,
# no network, every figure drawn, the animation advancing; screenshots kept in build/report_screenshots.
add_test(NAME report_browser COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.py
         $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/report_screenshots)
set_tests_properties(report_browser PROPERTIES TIMEOUT 180)
# Not in a sanitized build: its static library needs the sanitizer runtime at the consumer's link, and
# packaging is the normal build's to check.
if(NOT STRIDEMAP_SANITIZE)
  add_test(NAME install_and_find_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  # A walker of one's own built against the installed package, analyze and continue on it (issue 17
  # part 4, docs/own_walker.md). Installs what is built; compiles the example's one file.
  add_test(NAME out_of_tree_walker COMMAND bash ${PROJECT_SOURCE_DIR}/.ci/out-of-tree-test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(out_of_tree_walker PROPERTIES TIMEOUT 600)
endif()

# Robustness under disturbances (its own binary: it can be built and run alone).
add_executable(stridemap_robustness_tests test_robustness.cpp test_robustness_along.cpp)
target_link_libraries(stridemap_robustness_tests PRIVATE stridemap GTest::gtest_main)
target_compile_definitions(stridemap_robustness_tests PRIVATE STRIDEMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(stridemap_robustness_tests DISCOVERY_TIMEOUT 60)
add_test(NAME robustness_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robustness_cli_test.sh
  $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR}/data)
if(STRIDEMAP_WITH_MPI AND MPIEXEC_EXECUTABLE)
  # the same results from 2 MPI ranks as from one process
  add_test(NAME robustness_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh ${MPIEXEC_EXECUTABLE}
    $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR}/data)
  # stability-map (--boundaries), orbit-diagram and robustness --along: 2 ranks = 1 process, resumed too
  add_test(NAME grids_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_grids_test.sh ${MPIEXEC_EXECUTABLE}
    $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR}/data)
  if(STRIDEMAP_SANITIZE)
    # OpenMPI leaks in its own right: MPI_Init + MPI_Finalize alone leak ~120 KB in ~3350 allocations,
    # mostly from MCA plugins it has unloaded, so no suppression can name them. Memory errors still abort.
    set_tests_properties(robustness_mpi grids_mpi PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endif()

# Fuzz targets: only in a clang build with -DSTRIDEMAP_FUZZ=ON (.ci/run-sanitized).
if(STRIDEMAP_FUZZ)
  add_subdirectory(fuzz)
endif()

# Random configs within the documented key bounds end in a labelled outcome, never a crash or a hang
# (issue 16 part 5). The hang limit is CPU seconds per run: 20, and 200 for instrumented code (ASan
# and UBSan make the map about ten times slower), where a memory error or a leak also fails a run.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(property_cpu_seconds 20)
  if(STRIDEMAP_SANITIZE)
    set(property_cpu_seconds 200)
  endif()
  add_test(NAME property_random_configs_labelled_outcome
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/property_test.py $<TARGET_FILE:stridemap_cli>
      ${PROJECT_SOURCE_DIR}/data 60 16 ${property_cpu_seconds})
  set_tests_properties(property_random_configs_labelled_outcome PROPERTIES TIMEOUT 900)
endif()

# The Python module (python/, issue 20) with Debian's /usr/bin/python3 and pytest: its results equal
# the command's JSON, its errors name the key, its Jacobian equals finite differences, Ctrl-C stops it.
if(TARGET stridemap_python AND NOT STRIDEMAP_SANITIZE)
  add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:stridemap_python>;STRIDEMAP_CLI=$<TARGET_FILE:stridemap_cli>;STRIDEMAP_DATA=${PROJECT_SOURCE_DIR}/data")
endif()

# The longest tests first (ctest starts tests in decreasing COST), so that on a fresh machine, which
# has no timings of earlier runs, they do not start last and run on alone: about 35-50 s each, and
# the two Monte-Carlo chains about 110 s each in the sanitized build.
foreach(t out_of_tree_walker bad_input_cli plots report_browser)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES COST 100)
  endif()
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/long_gtests.cmake
  "set_tests_properties(Measures.MfptSampledChainAgreesWithTheMonteCarloOnItsTerrain\n"
  "  Measures.MfptSampledChainIsDeterministicAndResumes PROPERTIES COST 200)\n")
# after gtest_discover_tests' own include files, which define these tests
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/long_gtests.cmake)
