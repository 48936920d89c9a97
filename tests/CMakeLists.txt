find_package(GTest REQUIRED)
add_executable(stridemap_tests
  test_main.cpp
  test_biped3d.cpp
  test_compass_simplest.cpp
  test_impact.cpp
  test_simulation.cpp
  test_config.cpp
)
target_link_libraries(stridemap_tests PRIVATE stridemap GTest::gtest_main)
target_compile_definitions(stridemap_tests PRIVATE STRIDEMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(stridemap_tests DISCOVERY_TIMEOUT 60)
