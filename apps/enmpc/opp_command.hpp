#pragma once
// `enmpc opp`: the table of two-level optimal pulse patterns (docs/opp.md) over d switching
// angles per quarter period and a grid of modulation indices, written as the C++ source the
// library compiles in (.inc) or as CSV (.csv); or, with --compare, the compiled-in table's
// floor against ideal SVPWM at given pulse numbers, as a Markdown table on stdout.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace enmpc::app {

struct OppOptions {
  int min_angles = 1;
  int max_angles = 30;
  double m_min = 0.05;
  double m_step = 0.05;
  std::string out = "opp_2l.csv";
  bool quiet = false;
  std::vector<double> compare;  // pulse numbers: print the committed table against SVPWM
};

void add_opp_options(CLI::App& command, OppOptions& options);
// "" or the one line naming the bad flag and what it allows.
std::string check_opp_options(const OppOptions& options);
int opp_command(const OppOptions& options);

}  // namespace enmpc::app
