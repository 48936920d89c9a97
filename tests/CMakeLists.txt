find_package(GTest REQUIRED)
add_executable(stridemap_tests
  test_main.cpp
)
target_link_libraries(stridemap_tests PRIVATE stridemap GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(stridemap_tests DISCOVERY_TIMEOUT 60)
