#pragma once
// What enmpc-reproduce measured, and the page written from it. The page's text is a Markdown
// template (README.template.md beside this file) read at run time; every number and table in
// it is an fmt named argument ({enmpc_2_transitions:.0f}) whose value is computed here.

#include <map>
#include <string>
#include <vector>

#include "scenario_runner.hpp"
#include "sim/metrics.hpp"

namespace enmpc::study {

// One extra run made to measure the cause of a difference from the paper.
struct Probe {
  std::string label;
  sim::Scenario scenario;
  sim::Metrics metrics;
  bool failed = false;
};

struct Reproduction {
  std::map<std::string, sim::ScenarioFile> files;    // by scenario name (fig3_high_speed, ...)
  std::map<std::string, app::FileOutcome> outcomes;  // the same keys
  std::map<std::string, bool> plotted;               // figures drawn for that scenario
  std::map<std::string, std::vector<Probe>> probes;  // by study: "pj", "vdc", "dtc", ...
  bool quick = false;
};

// The page: `page_template` with every {name} (fmt's replacement fields, {name:.4f} with a
// format; literal braces as {{ and }}) replaced by the value measured under that name.
// Figures are referenced as figures/<scenario>/<name>.png. Returns "" and sets `error` to one
// line if the template asks for a name that is not measured or a format that does not fit.
std::string reproduction_page(const Reproduction& r, const std::string& page_template,
                              std::string& error);

}  // namespace enmpc::study
