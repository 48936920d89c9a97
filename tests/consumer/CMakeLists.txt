# A downstream project: find_package(stridemap) after `cmake --install`, then use the library.
cmake_minimum_required(VERSION 3.18)
project(stridemap_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(stridemap REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE stridemap::stridemap)
