#include "run_options.hpp"

#include <sstream>

#include <fmt/format.h>

#include "flag_checks.hpp"
#include "sim/one_line.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/settings.hpp"

namespace enmpc::app {
namespace {

bool given(const RunOptions& o, const std::string& flag) {
  auto it = o.options.find(flag);
  return it != o.options.end() && it->second->count() > 0;
}

// Step lengths in Ts separated by commas; each checked on its 64-bit value, before it is
// narrowed to int.
bool parse_schedule(const std::string& text, std::vector<int>& steps) {
  std::stringstream stream(text);
  std::string item;
  steps.clear();
  while (std::getline(stream, item, ',')) {
    std::size_t used = 0;
    long long n = 0;
    try {
      n = std::stoll(item, &used);
    } catch (...) {
      return false;
    }
    if (used != item.size() || n < 1 || n > kMaxStepMultiple) return false;
    steps.push_back(static_cast<int>(n));
  }
  return !steps.empty();
}

}  // namespace

void add_run_options(CLI::App& cmd, RunOptions& o) {
  const sim::Scenario defaults;
  cmd.add_option("scenario", o.scenario_file,
                 "Scenario file (TOML, see scenarios/ and docs/scenarios.md); flags override it. "
                 "Without it: the paper's 2 m/s experiment with ENMPC");
  cmd.add_option("--out", o.out,
                 "Folder for the results, replaced whole by each run (it must be new, empty or "
                 "hold earlier results only)")
      ->capture_default_str();
  cmd.add_flag("--quiet", o.quiet, "Print nothing but errors");
  o.options["--trace-every"] =
      cmd.add_option("--trace-every", o.trace_every,
                     "Write every N-th control step to trace.csv, in 1..1000000000 (switching.csv "
                     "and summary.json always use every step)")
          ->capture_default_str()
          ->type_name("INT")
          ->check(integer_check("--trace-every", 1, 1e9));
  cmd.add_option("--format", o.format,
                 "Trace file: csv (trace.csv) or mat (results.mat, MATLAB v5: structs trace and "
                 "summary; see docs/EMBEDDED.md)")
      ->capture_default_str();
  cmd.add_flag("--no-trace", o.no_trace,
               "Write neither trace.csv nor switching.csv, only summary.json (and the "
               "comparison)");
  cmd.add_flag("--plot", o.plot,
               "Also draw the figures (PNG and SVG, into OUT/figures) with gnuplot, if installed");
  for (const sim::NumberSetting& s : sim::number_settings()) {
    if (!s.flag) continue;
    double& value = o.numbers[s.flag];
    value = s.get(defaults);
    // range_text() carries the unit: "in (0, 3600] s".
    o.options[s.flag] =
        cmd.add_option(s.flag, value,
                       fmt::format("{}, in {} (file key {})", s.help, sim::range_text(s), s.key))
            ->capture_default_str()
            ->type_name(s.integer ? "INT" : "FLOAT")
            ->check(number_check(s));
  }
  for (const sim::ChoiceSetting& s : sim::choice_settings()) {
    if (!s.flag) continue;
    std::string& value = o.choices[s.flag];
    value = s.get(defaults);
    o.options[s.flag] =
        cmd.add_option(s.flag, value, fmt::format("{} (file key {})", s.help, s.key))
            ->capture_default_str();
  }
  o.options["--schedule"] = cmd.add_option(
      "--schedule", o.schedule,
      "ENMPC prediction step lengths in Ts, comma-separated (e.g. 1,1,4,4): at least Nu and at "
      "most 16 steps of 1..100 Ts, not rescaled by --ts; default: the one for Nu, the "
      "formulation and Ts (see --ts; file key controller.schedule)");
  o.options["--controller"] =
      cmd.add_option("--controller", o.controller,
                     "Controller of the default experiment (no scenario file): enmpc, dtc, foc or "
                     "lmpc (the linearised MPC of [10], docs/lmpc.md)")
          ->capture_default_str();
  cmd.add_flag("--true-flux", o.true_flux,
               "Give ENMPC the true secondary flux instead of the eq (15) estimate (file key "
               "controller.flux_source = \"true\")");
  cmd.add_flag("--no-preview", o.no_preview,
               "ENMPC holds w(k) over the horizon instead of previewing w(k+j) (file key "
               "controller.preview = false)");
}

std::string runs_from(const RunOptions& o, sim::ScenarioFile& file) {
  // Check every given flag before reading anything, so a bad flag is named as a flag.
  // Speeds and loads in the units of the machine (--machine, else the LIM's); with a scenario
  // file that names its own machine they are checked once it is read (below).
  const std::string flag_machine = given(o, "--machine") ? o.choices.at("--machine") : "lim";
  for (const sim::NumberSetting& s : sim::number_settings())
    if (s.flag && given(o, s.flag)) {
      const sim::NumberSetting range = sim::range_for_machine(s, flag_machine);
      if (!o.scenario_file.empty() && !given(o, "--machine") && sim::has_machine_range(s)) continue;
      if (std::string e = sim::check_number(range, o.numbers.at(s.flag)); !e.empty())
        return fmt::format("{} {}", s.flag, e);
    }
  for (const sim::ChoiceSetting& s : sim::choice_settings())
    if (s.flag && given(o, s.flag))
      if (std::string e = sim::check_choice(s, o.choices.at(s.flag)); !e.empty())
        return fmt::format("{} {}", s.flag, e);
  std::vector<int> schedule;
  if (given(o, "--schedule") && !parse_schedule(o.schedule, schedule))
    return fmt::format(
        "--schedule must be step lengths of 1..{} Ts separated by commas, e.g. 1,1,4,4 (got {})",
        kMaxStepMultiple, o.schedule);
  if (o.out.empty()) return "--out must name a folder";
  const bool controller_given = given(o, "--controller");
  if (controller_given && o.controller != "enmpc" && o.controller != "dtc" &&
      o.controller != "foc" && o.controller != "lmpc")
    return fmt::format("--controller must be enmpc, dtc, foc or lmpc (got {})",
                       sim::one_line(o.controller));
  if (controller_given && !o.scenario_file.empty())
    return "--controller selects the default experiment's controller; a scenario file names its "
           "own in [[controller]] tables";
  if (o.trace_every < 1 || o.trace_every > 1'000'000'000)
    return fmt::format("--trace-every must be an integer in 1..1000000000 (got {})", o.trace_every);
  if (o.no_trace && o.plot) return "--plot draws from trace.csv: it cannot go with --no-trace";
  if (o.format != "csv" && o.format != "mat")
    return fmt::format("--format must be csv or mat (got {})", o.format);
  if (o.format == "mat" && o.plot)
    return "--plot draws from trace.csv: it cannot go with --format mat";

  if (o.scenario_file.empty()) {
    file = {};
    file.name = "run";
    file.title = "ENMPC, the paper's high-speed experiment unless flags say otherwise";
    file.runs.push_back(sim::Scenario{});
    file.runs.back().name = "run";
    if (controller_given) {
      sim::Scenario& run = file.runs.back();
      run.controller_kind = o.controller == "dtc"    ? sim::ControllerKind::kDtc
                            : o.controller == "foc"  ? sim::ControllerKind::kFoc
                            : o.controller == "lmpc" ? sim::ControllerKind::kLmpc
                                                     : sim::ControllerKind::kEnmpc;
      run.label = o.controller == "dtc"    ? "DTC"
                  : o.controller == "foc"  ? "FOC"
                  : o.controller == "lmpc" ? "LMPC"
                                           : "ENMPC";
      file.title = fmt::format("{}, the paper's high-speed experiment unless flags say otherwise",
                               run.label);
    }
  } else {
    std::string error;
    if (!sim::load_scenario_file(o.scenario_file, file, error)) return error;
  }

  for (sim::Scenario& run : file.runs) {
    // The machine first: it sets the units of speeds and loads and the controller settings
    // the other flags override; then the ENMPC objective, whose settings the flags may give.
    for (const char* first : {"--machine", "--formulation"})
      for (const sim::ChoiceSetting& s : sim::choice_settings())
        if (given(o, first) && s.flag && std::string(s.flag) == first &&
            sim::in_scope(run, s.scope))
          s.set(run, o.choices.at(first));
    for (const sim::NumberSetting& s : sim::number_settings())
      if (s.flag && given(o, s.flag) && sim::in_scope(run, s.scope)) {
        const sim::NumberSetting range = sim::range_for_machine(s, run.machine.type);
        if (std::string e = sim::check_number(range, o.numbers.at(s.flag)); !e.empty())
          return fmt::format("{} {}", s.flag, e);
        s.set(run, o.numbers.at(s.flag));
      }
    for (const sim::ChoiceSetting& s : sim::choice_settings())
      if (s.flag && given(o, s.flag) && sim::in_scope(run, s.scope) &&
          std::string(s.flag) != "--formulation")
        s.set(run, o.choices.at(s.flag));
    if (run.controller_kind != sim::ControllerKind::kEnmpc) continue;
    if (o.true_flux) run.flux_source = sim::FluxSource::kTrue;
    if (o.no_preview) run.controller.reference_preview = false;
    if (given(o, "--schedule")) {
      if (std::string e = sim::check_schedule(schedule, run.controller.control_horizon); !e.empty())
        return fmt::format("--schedule {} (got {})", e, o.schedule);
      sim::set_schedule(run.controller, schedule);
    }
  }
  // A setting of one ENMPC objective applies to the runs of that objective; refused if no
  // ENMPC run has it.
  for (const sim::NumberSetting& s : sim::number_settings()) {
    const char* formulation = sim::formulation_of(s.scope);
    if (!formulation || !s.flag || !given(o, s.flag)) continue;
    bool enmpc = false, applied = false;
    for (const sim::Scenario& run : file.runs) {
      enmpc = enmpc || run.controller_kind == sim::ControllerKind::kEnmpc;
      applied = applied || sim::in_scope(run, s.scope);
    }
    if (enmpc && !applied)
      return fmt::format(
          "{} is a setting of the {} formulation (--formulation {}); no ENMPC run here uses it",
          s.flag, formulation, formulation);
  }
  for (const sim::Scenario& run : file.runs)
    if (std::string e = sim::validate(run); !e.empty())
      return fmt::format("{}{}", o.scenario_file.empty() ? "" : o.scenario_file + ": ", e);
  // A MAT v5 file cannot be appended to, so --format mat holds the kept rows in memory until the
  // end (about 240 B a row with matio's copy): bounded here, as CSV is bounded by streaming.
  constexpr long kMatMaxRows = 500'000;
  if (o.format == "mat" && !o.no_trace)
    for (const sim::Scenario& run : file.runs) {
      const long rows = (sim::step_count(run) + o.trace_every - 1) / o.trace_every;
      if (rows > kMatMaxRows)
        return fmt::format(
            "--format mat keeps the trace in memory: at most {} rows (got {} for {}); raise "
            "--trace-every, give --no-trace or use --format csv",
            kMatMaxRows, rows, sim::one_line(run.label));
    }
  return {};
}

}  // namespace enmpc::app
