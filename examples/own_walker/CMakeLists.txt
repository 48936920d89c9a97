# A walker of one's own against the installed stridemap (docs/own_walker.md):
#   cmake -S examples/own_walker -B build-own -DCMAKE_PREFIX_PATH=<stridemap's install prefix>
#   cmake --build build-own && build-own/own_walker analyze examples/own_walker/own_walker.yaml
# own_walker: the command line for the walker; rod_leg_walker: the library stridemap.load_walker loads
# into the Python module (it needs the stridemap library built position independent, as an install
# with the Python module has it).
cmake_minimum_required(VERSION 3.18)
project(own_walker LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(stridemap 0.1 REQUIRED)
add_executable(own_walker own_walker.cpp)
target_link_libraries(own_walker PRIVATE stridemap::cli)
add_library(rod_leg_walker MODULE rod_leg_walker_library.cpp)
target_link_libraries(rod_leg_walker PRIVATE stridemap::stridemap)
