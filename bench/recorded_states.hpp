#pragma once
// Moved to src/sim/recorded_steps.hpp (issue 12: one closed loop); these names stay for the
// benchmarks, tests and tools that replay recorded states.

#include "sim/recorded_steps.hpp"

namespace enmpc::bench {

using sim::controller_params;
using sim::experiment;
using sim::record_steps;
using sim::RecordedStep;

}  // namespace enmpc::bench
