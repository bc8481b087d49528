#pragma once
// `enmpc reproduce`: runs every paper scenario and the measurements behind each difference,
// draws the figures and writes docs/REPRODUCTION.md.

#include <string>

#include <CLI/CLI.hpp>

namespace enmpc::app {

struct ReproduceOptions {
  std::string scenarios = "scenarios";  // folder of the paper's scenario files
  std::string docs = "docs";            // REPRODUCTION.md and figures/ go here
  std::string out = "out/reproduce";    // traces and summaries of every run
  bool quick = false;                   // 50 ms runs, for tests of the command itself
};

void add_reproduce_options(CLI::App& command, ReproduceOptions& options);
int reproduce_command(const ReproduceOptions& options);

}  // namespace enmpc::app
