#pragma once
// What `enmpc reproduce` measured, and the report written from it.

#include <map>
#include <string>
#include <vector>

#include "scenario_runner.hpp"
#include "sim/metrics.hpp"

namespace enmpc::app {

// One extra run made to measure the cause of a difference from the paper.
struct Probe {
  std::string label;
  sim::Scenario scenario;
  sim::Metrics metrics;
  bool failed = false;
};

struct Reproduction {
  std::map<std::string, sim::ScenarioFile> files;    // by scenario name (fig3_high_speed, ...)
  std::map<std::string, FileOutcome> outcomes;       // the same keys
  std::map<std::string, bool> plotted;               // figures drawn for that scenario
  std::map<std::string, std::vector<Probe>> probes;  // by study: "pj", "vdc", "dtc", ...
  bool quick = false;
};

// Markdown of docs/REPRODUCTION.md; figures are referenced as figures/<scenario>/<name>.png.
std::string reproduction_report(const Reproduction& r);

}  // namespace enmpc::app
