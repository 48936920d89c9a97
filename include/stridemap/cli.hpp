// The stridemap command line as a library entry point (target stridemap::cli of the installed
// package). A program that registers its own walker first (stridemap/register_walker.hpp) gets every
// subcommand for it (docs/own_walker.md, examples/own_walker).
#pragma once

namespace stridemap {

// Runs `stridemap` with these arguments (argv[0] the program's name); returns the exit code
// (0 done, 1 numerical outcome, 2 bad input, 3 internal error, 4 budget, 5 resources).
// `installed_datadir`: DATADIR of the stridemap install the program was built against (its
// stridemap/analysis holds the --plot scripts), or nullptr: beside the running command, else the
// source tree's.
int run_cli_installed(int argc, char** argv, const char* installed_datadir);

// A program built against an installed stridemap gets STRIDEMAP_INSTALLED_DATADIR from
// stridemapConfig.cmake (target stridemap::cli), so its --plot finds the installed scripts.
inline int run_cli(int argc, char** argv) {
#ifdef STRIDEMAP_INSTALLED_DATADIR
  return run_cli_installed(argc, argv, STRIDEMAP_INSTALLED_DATADIR);
#else
  return run_cli_installed(argc, argv, nullptr);
#endif
}

}  // namespace stridemap
