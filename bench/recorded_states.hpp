#pragma once
// The recorded steps of src/sim/recorded_steps.hpp (stepped by the one closed loop) under the
// names the benchmarks, tests and tools that replay recorded states use.

#include "sim/recorded_steps.hpp"

namespace enmpc::bench {

using sim::controller_params;
using sim::experiment;
using sim::record_steps;
using sim::RecordedStep;

}  // namespace enmpc::bench
