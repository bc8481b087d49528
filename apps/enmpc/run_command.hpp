#pragma once
// `enmpc run`: simulate each run of a scenario, write its trace and summary (and a comparison
// table when there are several), print the key figures.

#include "run_options.hpp"

namespace enmpc::app {

// Returns the process exit code: 0 success, 1 a simulation failed, 2 bad input.
int run_command(const RunOptions& options);

}  // namespace enmpc::app
