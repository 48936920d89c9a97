find_package(GTest REQUIRED)
add_executable(stridemap_tests
  test_biped3d.cpp
  test_compass_simplest.cpp
  test_impact.cpp
  test_simulation.cpp
  test_adams_integrator.cpp
  test_config.cpp
  test_return_map.cpp
  test_multiple_shooting.cpp
  test_data_configs.cpp
  test_diagrams.cpp
  test_continuation.cpp
  test_bifurcation_curves.cpp
  test_parallel.cpp
)
target_link_libraries(stridemap_tests PRIVATE stridemap GTest::gtest_main)
target_compile_definitions(stridemap_tests PRIVATE STRIDEMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STRIDEMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
include(GoogleTest)
gtest_discover_tests(stridemap_tests DISCOVERY_TIMEOUT 60)

# The command line as a user meets it (help, JSON keys, bad input, labelled failures).
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR}/data)
# Compute budget, thread start and write failures, degenerate cycles (issue 16 part 4).
add_test(NAME faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.sh $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR}/data)
add_test(NAME plots COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plots_test.sh $<TARGET_FILE:stridemap_cli> ${PROJECT_SOURCE_DIR})
add_test(NAME install_and_find_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})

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
endif()
