// The machine refused a resource a run needs: a thread, memory, or disk space for a journal or an
// output file. Not bad input (the same command succeeds with more resources or fewer threads) and not
// a fault of the tool: the command line labels it `resources` (exit code 5). What a journalled run
// finished before the refusal is kept, so a rerun resumes.
#pragma once

#include <stdexcept>
#include <string>

namespace stridemap {

struct ResourceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace stridemap
