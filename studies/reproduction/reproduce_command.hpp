#pragma once
// enmpc-reproduce: runs every paper scenario and the measurements behind each difference,
// draws the figures and writes the page of the reproduction study. By default everything goes
// under out/reproduce/; --study copies the page and its figures over the committed study.

#include <string>

#include <CLI/CLI.hpp>

namespace enmpc::study {

struct ReproduceOptions {
  std::string scenarios = "scenarios";  // folder of the paper's scenario files
  std::string page_template = "studies/reproduction/README.template.md";  // the page's text
  std::string out = "out/reproduce";  // runs/<scenario>/ (traces, summaries), page/ (README.md,
                                      // figures/<scenario>/)
  std::string study;                  // if set, the page and figures are copied there too
  bool quick = false;                 // 50 ms runs, for tests of the tool itself
};

void add_reproduce_options(CLI::App& command, ReproduceOptions& options);
int reproduce_command(const ReproduceOptions& options);

// Every message is one line on stderr, user text escaped (sim/one_line.hpp).
void print_error(const std::string& text);

}  // namespace enmpc::study
