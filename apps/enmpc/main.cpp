// enmpc: speed control of a linear induction motor by enumerative nonlinear MPC.

#include <algorithm>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "bench_command.hpp"
#include "opp_command.hpp"
#include "pareto_command.hpp"
#include "rt_command.hpp"
#include "run_command.hpp"
#include "run_options.hpp"
#include "settings_command.hpp"
#include "sim/one_line.hpp"
#include "sim/program_version.hpp"
#include "sim/suggest.hpp"
#include "sweep_command.hpp"

namespace {

// " (did you mean --speed?)" for the first --word of argv that is no long flag of `command`.
std::string flag_suggestion(const CLI::App& command, int argc, char** argv) {
  std::vector<std::string> flags;
  for (const CLI::Option* option : command.get_options())
    for (const std::string& name : option->get_lnames()) flags.push_back("--" + name);
  for (int i = 1; i < argc; ++i) {
    const std::string word(argv[i]);
    if (word == "--") break;  // what follows is not a flag
    if (word.rfind("--", 0) != 0) continue;
    const std::string flag = word.substr(0, word.find('='));
    if (std::find(flags.begin(), flags.end(), flag) != flags.end()) continue;
    return enmpc::sim::did_you_mean(flag, flags);
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "enmpc: enumerative nonlinear MPC speed control of a linear induction motor "
      "(Thomas & Hansson). Run `enmpc run --help` for the experiment flags."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show the help of every subcommand");
  // The project version (CMakeLists.txt's project(), as Python's enmpc.__version__) and the build.
  app.set_version_flag(
      "--version", [] { return enmpc::sim::program_version(); },
      "Print the version and build id, then exit");

  enmpc::app::RunOptions run_options;
  CLI::App* run = app.add_subcommand(
      "run",
      "Simulate the closed loop of a scenario file, or by default the paper's high-speed "
      "experiment (0 -> 2 m/s in 0.2 s, load 350 -> 500 N at 0.5 s, 1 s, ENMPC), and write "
      "trace.csv and summary.json");
  enmpc::app::add_run_options(*run, run_options);

  enmpc::app::SettingsOptions settings_options;
  CLI::App* settings = app.add_subcommand(
      "settings",
      "List every key of a scenario file (and its flag, range, unit and default): the run's and "
      "each machine's, converter's and controller's");
  enmpc::app::add_settings_options(*settings, settings_options);

  enmpc::app::BenchOptions bench_options;
  CLI::App* bench = app.add_subcommand(
      "bench",
      "Time the exact ENMPC search per step for Nu = 1..max-nu against Algorithm 1, and the "
      "linearised MPC of [10] (active set and Ipopt)");
  enmpc::app::add_bench_options(*bench, bench_options);
  enmpc::app::RtOptions rt_options;
  CLI::App* rt = app.add_subcommand(
      "rt", "Run controller and simulated plant in a 10 kHz loop on absolute deadlines");
  enmpc::app::add_rt_options(*rt, rt_options);

  enmpc::app::SweepOptions sweep_options;
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Run every point of a sweep spec (TOML, e.g. studies/sweeps/*.toml: axes, grids, random/LHS "
      "designs, Monte-Carlo plants) on threads or MPI ranks into OUT/results.sqlite and "
      "results.csv");
  enmpc::app::add_sweep_options(*sweep, sweep_options);
  enmpc::app::ParetoOptions pareto_options;
  CLI::App* pareto =
      app.add_subcommand("pareto",
                         "Pareto fronts of a sweep per controller (pareto.csv, .png, .svg), or the "
                         "distributions of a Monte-Carlo sweep");
  enmpc::app::add_pareto_options(*pareto, pareto_options);
  enmpc::app::OppOptions opp_options;
  CLI::App* opp = app.add_subcommand(
      "opp",
      "Optimal pulse patterns of the two-level inverter (the harmonic-flux floor at pulse number "
      "2d + 1) over d switching angles and a grid of modulation indices, as a .inc or .csv table");
  enmpc::app::add_opp_options(*opp, opp_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11 says "A subcommand is required" also for a misspelt one: name it.
    std::string message = e.what();
    if (!app.get_subcommands().empty()) {
      message += flag_suggestion(*app.get_subcommands().front(), argc, argv);
    } else {
      std::string first;
      for (int i = 1; i < argc && first.empty(); ++i)
        if (argv[i][0] != '-') first = argv[i];
      std::vector<std::string> names;
      for (const CLI::App* command : {run, sweep, pareto, opp, settings, bench, rt})
        names.push_back(command->get_name());
      message = first.empty()
                    ? "a subcommand is required: run, sweep, pareto, opp, settings, bench or rt"
                    : fmt::format(
                          "unknown subcommand '{}': must be run, sweep, pareto, opp, settings, "
                          "bench or rt{}",
                          first, enmpc::sim::did_you_mean(first, names));
    }
    fmt::print(stderr, "enmpc: error: {} (see enmpc --help)\n", enmpc::sim::one_line(message));
    return 2;
  }
  // Whatever escapes (an allocation that fails) still ends in one line, not an abort.
  try {
    if (run->parsed()) return enmpc::app::run_command(run_options);
    if (sweep->parsed()) return enmpc::app::sweep_command(sweep_options);
    if (pareto->parsed()) return enmpc::app::pareto_command(pareto_options);
    if (opp->parsed()) return enmpc::app::opp_command(opp_options);
    if (settings->parsed()) return enmpc::app::settings_command(settings_options);
    for (auto [command, error] : {std::pair{bench, enmpc::app::check_bench_options(bench_options)},
                                  std::pair{rt, enmpc::app::check_rt_options(rt_options)}}) {
      if (command->parsed() && !error.empty()) {
        fmt::print(stderr, "enmpc {}: error: {}\n", command->get_name(),
                   enmpc::sim::one_line(error));
        return 2;
      }
    }
    if (bench->parsed()) return enmpc::app::bench_command(bench_options);
    if (rt->parsed()) return enmpc::app::rt_command(rt_options);
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "enmpc: error: out of memory (please report the command: every run "
               "should fit in bounded memory)\n");
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "enmpc: error: {}\n", enmpc::sim::one_line(e.what()));
    return 1;
  }
  return 2;
}
