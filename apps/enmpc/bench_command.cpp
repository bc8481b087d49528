#include "bench_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bench_lmpc.hpp"
#include "flag_checks.hpp"
#include "sim/algorithm1_baseline.hpp"
#include "sim/generic_bench.hpp"
#include "sim/one_line.hpp"
#include "sim/percentile.hpp"
#include "sim/recorded_steps.hpp"
#include "sim/settings.hpp"

namespace enmpc::app {
namespace {

using Clock = std::chrono::steady_clock;

struct Row {
  int nu;
  double median_ns, p99_ns, max_ns;
  double p999_ns;
  double nodes;             // prediction steps per decision, mean
  double exhaustive_nodes;  // 8^Nu sequences of N steps each
  double baseline_ratio;    // median Algorithm 1 time / median fast time, same states
};

// The nearest-rank percentile of summary.json and `enmpc rt` (sim/percentile.hpp).
double percentile(std::vector<double> v, double q) {
  return sim::nearest_rank_percentile(std::move(v), q);
}

Row measure(int nu, int repeats, CostFormulation formulation, double pj) {
  std::vector<sim::RecordedStep> steps;
  std::vector<std::size_t> starts;  // where each experiment begins in `steps`
  EnmpcParams<double> params;
  for (double speed : {2.0, 0.1}) {
    const sim::Scenario scenario = sim::experiment(speed, nu, formulation, pj);
    params = sim::controller_params(scenario);
    starts.push_back(steps.size());
    const auto recorded = sim::record_steps(scenario);
    steps.insert(steps.end(), recorded.begin(), recorded.end());
  }

  // The controller replays each run in order, exactly as it ran in the loop (J_opt seeded by
  // its previous optimum), each step timed on its own.
  Enmpc<double> controller(params);
  std::vector<double> ns;
  ns.reserve(steps.size() * static_cast<std::size_t>(repeats));
  std::uint64_t nodes = 0;
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t k = 0; k < steps.size(); ++k) {
      if (std::find(starts.begin(), starts.end(), k) != starts.end()) controller.reset();
      const auto t0 = Clock::now();
      const EnmpcDecision<double> d = controller.step(steps[k].input);
      const auto t1 = Clock::now();
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
      nodes += d.nodes;
    }
  }

  // Algorithm 1 from scratch on a sample of the same states (all of them for small Nu).
  // (Algorithm 1 is objective (13): no baseline for the trade-off formulation.)
  const sim::Algorithm1Baseline baseline(params);
  const std::size_t stride = nu <= 2 ? 1 : (nu == 3 ? 10 : (nu == 4 ? 50 : 200));
  std::vector<double> baseline_ns;
  for (std::size_t k = 0; k < steps.size() && !params.tradeoff(); k += stride) {
    const auto t0 = Clock::now();
    const auto result = baseline.step(steps[k].input, steps[k].integral_error, steps[k].previous);
    const auto t1 = Clock::now();
    (void)result;
    baseline_ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
  }

  EnmpcSearch<double> search;
  search.configure(params);
  Row row;
  row.nu = nu;
  row.median_ns = percentile(ns, 0.5);
  row.p99_ns = percentile(ns, 0.99);
  row.p999_ns = percentile(ns, 0.999);
  row.max_ns = *std::max_element(ns.begin(), ns.end());
  row.nodes = static_cast<double>(nodes) / static_cast<double>(ns.size());
  row.exhaustive_nodes = static_cast<double>(search.exhaustive_nodes());
  row.baseline_ratio = baseline_ns.empty() ? 0.0 : percentile(baseline_ns, 0.5) / row.median_ns;
  return row;
}

// The anytime mode in closed loop: both experiments with a node budget per step.
struct AnytimeRow {
  long budget;  // 0 = none (exact)
  double bites_pct;
  double rms_fast, rms_slow;                  // RMS speed error after the ramp [m/s]
  double transitions_fast, transitions_slow;  // leg transitions per second
  double p50_ns, p999_ns, max_ns;
};

AnytimeRow measure_anytime(int nu, long budget) {
  AnytimeRow row{};
  row.budget = budget;
  std::vector<double> ns;
  long bites = 0, steps_total = 0;
  for (double speed : {2.0, 0.1}) {
    sim::Scenario scenario = sim::experiment(speed, nu);
    if (budget > 0) scenario.controller.set("node_budget", static_cast<double>(budget));
    const auto steps = sim::record_steps(scenario);
    // Replaying in order through a fresh controller reproduces the run; time each step.
    Enmpc<double> controller(sim::controller_params(scenario));
    double sq = 0;
    long held = 0, transitions_count = 0;
    SwitchIndex previous = controller.applied();
    const double Ts = sim::controller_params(scenario).Ts;
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const sim::RecordedStep& s = steps[k];
      const auto t0 = Clock::now();
      const EnmpcDecision<double> d = controller.step(s.input);
      const auto t1 = Clock::now();
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
      bites += d.budget_exhausted;
      ++steps_total;
      transitions_count += transitions(previous, controller.applied());
      previous = controller.applied();
      if (static_cast<double>(k) * Ts >= 0.2) {  // after the ramp, as summary.json
        const double e = s.input.w[0] - s.input.measured.v;
        sq += e * e;
        ++held;
      }
    }
    const double rms = std::sqrt(sq / static_cast<double>(std::max(1L, held)));
    const double seconds = static_cast<double>(steps.size()) * Ts;
    (speed > 1 ? row.rms_fast : row.rms_slow) = rms;
    (speed > 1 ? row.transitions_fast : row.transitions_slow) =
        static_cast<double>(transitions_count) / seconds;
  }
  row.bites_pct = 100.0 * static_cast<double>(bites) / static_cast<double>(steps_total);
  row.p50_ns = percentile(ns, 0.5);
  row.p999_ns = percentile(ns, 0.999);
  row.max_ns = *std::max_element(ns.begin(), ns.end());
  return row;
}

// The generic exact search (control/generic_search.hpp) on the three-level NPC inverter, on
// the LIM states of both experiments (sim/generic_bench.hpp): 27^Nu sequences.
int npc3_command(const BenchOptions& o) {
  const int max_nu = std::min(o.max_nu, 3);
  nlohmann::ordered_json out;
  out["converter"] = "npc3";
  out["rows"] = nlohmann::ordered_json::array();
  if (!o.json)
    fmt::print(
        "ENMPC generic exact search on the NPC three-level inverter (27 states, -1 <-> +1 "
        "forbidden,\nneutral-point weight 100 /V^2), states of the 2 m/s and 0.1 m/s "
        "experiments\n\n{:>3} {:>11} {:>11} {:>11} {:>11} {:>10} {:>12} {:>9}\n",
        "Nu", "median ns", "p99 ns", "p99.9 ns", "max ns", "nodes", "27^Nu N", "visited");
  for (int nu = 1; nu <= max_nu; ++nu) {
    std::vector<sim::RecordedStep> steps;
    EnmpcParams<double> params;
    for (double speed : {2.0, 0.1}) {
      const sim::Scenario scenario = sim::experiment(speed, nu);
      params = sim::controller_params(scenario);
      const auto recorded = sim::record_steps(scenario);
      steps.insert(steps.end(), recorded.begin(), recorded.end());
    }
    const sim::GenericBenchRow r = sim::measure_generic_search(steps, params, o.repeats);
    if (r.ns.empty()) continue;
    const double visited = 100.0 * r.nodes / r.exhaustive_nodes;
    out["rows"].push_back({{"controller", "enmpc"},
                           {"converter", "npc3"},
                           {"nu", nu},
                           {"median_ns", percentile(r.ns, 0.5)},
                           {"p99_ns", percentile(r.ns, 0.99)},
                           {"p999_ns", percentile(r.ns, 0.999)},
                           {"max_ns", percentile(r.ns, 1.0)},
                           {"nodes", r.nodes},
                           {"exhaustive_nodes", r.exhaustive_nodes},
                           {"visited_pct", visited}});
    if (!o.json)
      fmt::print("{:>3} {:>11.0f} {:>11.0f} {:>11.0f} {:>11.0f} {:>10.1f} {:>12.0f} {:>8.2f}%\n",
                 nu, percentile(r.ns, 0.5), percentile(r.ns, 0.99), percentile(r.ns, 0.999),
                 percentile(r.ns, 1.0), r.nodes, r.exhaustive_nodes, visited);
  }
  if (o.json) {
    fmt::print("{}\n", out.dump(2));
  } else {
    fmt::print(
        "\nnodes: prediction steps per decision (mean); 27^Nu N: every sequence predicted from\n"
        "scratch; visited: nodes / 27^Nu N (the pruning). Nu is capped at 3 here.\n");
  }
  return 0;
}

int anytime_command(const BenchOptions& o) {
  std::vector<AnytimeRow> rows;
  for (long budget : {0L, 8000L, 4000L, 2000L, 1000L, 500L})
    rows.push_back(measure_anytime(o.anytime_nu, budget));
  if (o.json) {
    nlohmann::ordered_json out;
    out["nu"] = o.anytime_nu;
    out["rows"] = nlohmann::ordered_json::array();
    for (const AnytimeRow& r : rows)
      out["rows"].push_back({{"node_budget", r.budget},
                             {"budget_exhausted_pct", r.bites_pct},
                             {"rms_speed_error_2", r.rms_fast},
                             {"rms_speed_error_0_1", r.rms_slow},
                             {"transitions_per_s_2", r.transitions_fast},
                             {"transitions_per_s_0_1", r.transitions_slow},
                             {"median_ns", r.p50_ns},
                             {"p999_ns", r.p999_ns},
                             {"max_ns", r.max_ns}});
    fmt::print("{}\n", out.dump(2));
    return 0;
  }
  fmt::print(
      "ENMPC anytime mode, Nu = {}, closed loop, 2 m/s and 0.1 m/s experiments (1 s each)\n\n",
      o.anytime_nu);
  fmt::print("{:>8} {:>8} {:>11} {:>11} {:>10} {:>10} {:>9} {:>10} {:>10}\n", "budget", "bites %",
             "rms 2 m/s", "rms 0.1", "trans 2", "trans 0.1", "p50 ns", "p99.9 ns", "max ns");
  for (const AnytimeRow& r : rows)
    fmt::print(
        "{:>8} {:>8.2f} {:>11.5f} {:>11.5f} {:>10.0f} {:>10.0f} {:>9.0f} {:>10.0f} {:>10.0f}\n",
        r.budget > 0 ? fmt::format("{}", r.budget) : std::string("none"), r.bites_pct, r.rms_fast,
        r.rms_slow, r.transitions_fast, r.transitions_slow, r.p50_ns, r.p999_ns, r.max_ns);
  fmt::print(
      "\nbudget: prediction steps per decision; bites: steps where it ran out; rms: speed\n"
      "error after the 0.2 s ramp [m/s]; trans: leg transitions per second.\n");
  return 0;
}

}  // namespace

void add_bench_options(CLI::App& cmd, BenchOptions& o) {
  // Nu has the range of `enmpc run --nu` (sim/settings.hpp).
  const sim::NumberSetting& nu = sim::number_setting_of_flag("--nu");
  cmd.add_flag("--json", o.json, "Print {\"rows\": [...]} as JSON instead of a table");
  cmd.add_option("--max-nu", o.max_nu,
                 fmt::format("Largest control horizon Nu timed, in {}", sim::range_text(nu)))
      ->capture_default_str()
      ->type_name("INT")
      ->check(number_check(nu));
  cmd.add_option("--repeats", o.repeats,
                 "Replays of each recorded experiment (2 x 10,000 steps), in 1..20")
      ->capture_default_str()
      ->type_name("INT")
      ->check(integer_check("--repeats", 1, 20));
  cmd.add_flag("--anytime", o.anytime,
               "Instead: the anytime mode in closed loop for node budgets none, 8000 ... 500");
  cmd.add_option("--anytime-nu", o.anytime_nu,
                 fmt::format("Control horizon of --anytime, in {}", sim::range_text(nu)))
      ->capture_default_str()
      ->type_name("INT")
      ->check(number_check(nu));
  cmd.add_option("--lmpc-ipopt-steps", o.lmpc_ipopt_steps,
                 "Closed-loop steps per experiment timed for the linearised MPC with Ipopt "
                 "(~25 ms each), in [0, 100000]; 0 skips Ipopt")
      ->capture_default_str();
  cmd.add_flag("--no-lmpc", o.no_lmpc, "Skip the linearised MPC's rows (docs/lmpc.md)");
  cmd.add_option("--formulation", o.formulation,
                 "Objective timed: paper (objective 13, with the Algorithm 1 comparison) or "
                 "tradeoff (docs/TRADEOFF.md)")
      ->capture_default_str();
  cmd.add_option("--pj", o.pj, "Switching weight P_j of the timed runs, in [0, 1e12]")
      ->capture_default_str();
  cmd.add_option("--converter", o.converter,
                 "Converter: 2l (the fast LIM search) or npc3 (the generic exact search on the "
                 "three-level NPC inverter, Nu <= 3, docs/converters.md)")
      ->capture_default_str();
}

std::string check_bench_options(const BenchOptions& o) {
  const sim::NumberSetting& nu = sim::number_setting_of_flag("--nu");
  if (std::string e = sim::check_number(nu, o.max_nu); !e.empty()) return "--max-nu " + e;
  if (o.repeats < 1 || o.repeats > 20)
    return fmt::format("--repeats must be an integer in 1..20 (got {})", o.repeats);
  if (std::string e = sim::check_number(nu, o.anytime_nu); !e.empty()) return "--anytime-nu " + e;
  if (o.lmpc_ipopt_steps < 0 || o.lmpc_ipopt_steps > 100000)
    return fmt::format("--lmpc-ipopt-steps must be an integer in [0, 100000] (got {})",
                       o.lmpc_ipopt_steps);
  if (o.formulation != "paper" && o.formulation != "tradeoff")
    return "--formulation must be paper or tradeoff (got " + sim::one_line(o.formulation) + ")";
  if (!std::isfinite(o.pj) || o.pj < 0 || o.pj > 1e12)
    return fmt::format("--pj must be a finite number in [0, 1e12] (got {})", o.pj);
  if (o.converter != "2l" && o.converter != "npc3")
    return "--converter must be 2l or npc3 (got " + sim::one_line(o.converter) + ")";
  return {};
}

int bench_command(const BenchOptions& o) {
  if (o.anytime) return anytime_command(o);
  if (o.converter == "npc3") return npc3_command(o);
  std::vector<Row> rows;
  const CostFormulation formulation =
      o.formulation == "tradeoff" ? CostFormulation::kTradeoff : CostFormulation::kPaper;
  for (int nu = 1; nu <= o.max_nu; ++nu) rows.push_back(measure(nu, o.repeats, formulation, o.pj));
  const std::vector<LmpcBenchRow> lmpc =
      o.no_lmpc ? std::vector<LmpcBenchRow>{} : measure_lmpc(o.max_nu, o.lmpc_ipopt_steps);
  if (o.json) {
    nlohmann::ordered_json out;
    out["rows"] = nlohmann::ordered_json::array();
    for (const Row& r : rows)
      out["rows"].push_back({{"controller", "enmpc"},
                             {"nu", r.nu},
                             {"median_ns", r.median_ns},
                             {"p99_ns", r.p99_ns},
                             {"p999_ns", r.p999_ns},
                             {"max_ns", r.max_ns},
                             {"nodes", r.nodes},
                             {"exhaustive_nodes", r.exhaustive_nodes},
                             {"baseline_ratio", r.baseline_ratio}});
    for (const LmpcBenchRow& r : lmpc)
      out["rows"].push_back({{"controller", "lmpc"},
                             {"solver", r.solver},
                             {"nu", r.nu},
                             {"n", r.n},
                             {"speed", r.speed},
                             {"steps", r.steps},
                             {"median_ns", r.median_ns},
                             {"p99_ns", r.p99_ns},
                             {"max_ns", r.max_ns},
                             {"solver_failures", r.solver_failures},
                             {"rms_speed_error", r.rms_speed_error}});
    fmt::print("{}\n", out.dump(2));
    return 0;
  }
  fmt::print(
      "ENMPC exact search per controller step, states of the 2 m/s and 0.1 m/s experiments\n"
      "(objective: {}, Pj = {:g}; schedule: Nu <= 2: Ts,Ts,4Ts,4Ts; Nu > 2: Nu x Ts then "
      "4Ts,4Ts{})\n\n",
      o.formulation, o.pj, formulation == CostFormulation::kTradeoff ? "; tradeoff adds 8Ts" : "");
  fmt::print("{:>3} {:>11} {:>11} {:>11} {:>11} {:>10} {:>11} {:>9}\n", "Nu", "median ns", "p99 ns",
             "p99.9 ns", "max ns", "nodes", "exhaustive", "speed-up");
  for (const Row& r : rows)
    fmt::print("{:>3} {:>11.0f} {:>11.0f} {:>11.0f} {:>11.0f} {:>10.0f} {:>11.0f} {:>8.1f}x\n",
               r.nu, r.median_ns, r.p99_ns, r.p999_ns, r.max_ns, r.nodes, r.exhaustive_nodes,
               r.baseline_ratio);
  fmt::print(
      "\nnodes: prediction steps per decision (mean); exhaustive: 8^Nu sequences x N steps;\n"
      "speed-up: median time of Algorithm 1 transcribed directly / median time here.\n");
  if (lmpc.empty()) return 0;
  fmt::print(
      "\nLinearised MPC of [10] (docs/lmpc.md) per closed-loop step (linearise, build the QP, "
      "solve,\nSVPWM), N = 10, 10 kHz carrier, the 2 m/s and 0.1 m/s experiments\n\n");
  fmt::print("{:>10} {:>3} {:>6} {:>7} {:>11} {:>11} {:>11} {:>9} {:>10}\n", "solver", "Nu",
             "speed", "steps", "median ns", "p99 ns", "max ns", "failures", "rms m/s");
  for (const LmpcBenchRow& r : lmpc)
    fmt::print("{:>10} {:>3} {:>6.1f} {:>7} {:>11.0f} {:>11.0f} {:>11.0f} {:>9} {:>10.5f}\n",
               r.solver, r.nu, r.speed, r.steps, r.median_ns, r.p99_ns, r.max_ns, r.solver_failures,
               r.rms_speed_error);
  fmt::print("\nrms: speed error after the 0.2 s ramp (0 for runs shorter than the ramp).\n");
  return 0;
}

}  // namespace enmpc::app
