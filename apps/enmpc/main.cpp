// enmpc: speed control of a linear induction motor by enumerative nonlinear MPC.

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "run_command.hpp"
#include "run_options.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "enmpc: enumerative nonlinear MPC speed control of a linear induction motor "
      "(Thomas & Hansson). Run `enmpc run --help` for the experiment flags."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show the help of every subcommand");

  enmpc::app::RunOptions run_options;
  CLI::App* run = app.add_subcommand(
      "run",
      "Simulate the closed loop of a scenario file, or by default the paper's high-speed "
      "experiment (0 -> 2 m/s in 0.2 s, load 350 -> 500 N at 0.5 s, 1 s, ENMPC), and write "
      "trace.csv and summary.json");
  enmpc::app::add_run_options(*run, run_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "enmpc: error: {} (see enmpc --help)\n", e.what());
    return 2;
  }

  if (run->parsed()) return enmpc::app::run_command(run_options);
  return 2;
}
