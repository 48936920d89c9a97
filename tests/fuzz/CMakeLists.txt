# libFuzzer targets (clang, -DSTRIDEMAP_FUZZ=ON): the config loader and the CLI's argument parsing.
# Each runs as a ctest entry for a bounded time over its seed corpus (a copy: new inputs stay in the
# build folder, the corpus in git only changes by hand).
set(STRIDEMAP_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs under ctest")

# The config sources are compiled again with the fuzzer's coverage instrumentation (the library is
# not: -fsanitize=fuzzer-no-link everywhere would mean a second full sanitized build); being linked
# first, they take the place of the archive's copies.
add_executable(fuzz_config fuzz_config.cpp ${PROJECT_SOURCE_DIR}/src/config/config.cpp
  ${PROJECT_SOURCE_DIR}/src/config/registry.cpp ${PROJECT_SOURCE_DIR}/src/config/keys.cpp)
target_link_libraries(fuzz_config PRIVATE yaml-cpp)
target_link_libraries(fuzz_config PRIVATE stridemap)
target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)

# The subcommands' option registration is stridemap_commands, compiled with the fuzzer's coverage
# instrumentation in this build (the top-level CMakeLists.txt).
add_executable(fuzz_cli_args fuzz_cli_args.cpp)
target_link_libraries(fuzz_cli_args PRIVATE stridemap_commands nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_options(fuzz_cli_args PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_cli_args PRIVATE -fsanitize=fuzzer)

foreach(target config cli)
  if(target STREQUAL "cli")
    set(exe fuzz_cli_args)
  else()
    set(exe fuzz_config)
  endif()
  add_test(NAME fuzz_${target}
    COMMAND bash -c "rm -rf corpus_${target} && cp -r '${CMAKE_CURRENT_SOURCE_DIR}/corpus_${target}' corpus_${target} && exec \"$0\" -max_total_time=${STRIDEMAP_FUZZ_SECONDS} -rss_limit_mb=2048 -max_len=8192 -timeout=10 -print_final_stats=1 corpus_${target}" $<TARGET_FILE:${exe}>
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz_${target} PROPERTIES TIMEOUT 300 COST 100)  # started first, as tests/CMakeLists.txt says
endforeach()
