#pragma once
// `enmpc run`: simulate one scenario, write its trace and summary, print the key figures.

#include "run_options.hpp"

namespace enmpc::app {

// Returns the process exit code: 0 success, 1 the simulation failed, 2 bad input.
int run_command(const RunOptions& options);

}  // namespace enmpc::app
