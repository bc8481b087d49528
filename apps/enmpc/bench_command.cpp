#include "bench_command.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "algorithm1_baseline.hpp"
#include "recorded_states.hpp"

namespace enmpc::app {
namespace {

using Clock = std::chrono::steady_clock;

struct Row {
  int nu;
  double median_ns, p99_ns, max_ns;
  double nodes;             // prediction steps per decision, mean
  double exhaustive_nodes;  // 8^Nu sequences of N steps each
  double baseline_ratio;    // median Algorithm 1 time / median fast time, same states
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  return v[i];
}

Row measure(int nu, int repeats) {
  std::vector<bench::RecordedStep> steps;
  std::vector<std::size_t> starts;  // where each experiment begins in `steps`
  EnmpcParams<double> params;
  for (double speed : {2.0, 0.1}) {
    const sim::Scenario scenario = bench::experiment(speed, nu);
    params = bench::controller_params(scenario);
    starts.push_back(steps.size());
    const auto recorded = bench::record_steps(scenario);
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
  const bench::Algorithm1Baseline baseline(params);
  const std::size_t stride = nu <= 2 ? 1 : (nu == 3 ? 10 : (nu == 4 ? 50 : 200));
  std::vector<double> baseline_ns;
  for (std::size_t k = 0; k < steps.size(); k += stride) {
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
  row.max_ns = *std::max_element(ns.begin(), ns.end());
  row.nodes = static_cast<double>(nodes) / static_cast<double>(ns.size());
  row.exhaustive_nodes = static_cast<double>(search.exhaustive_nodes());
  row.baseline_ratio = percentile(baseline_ns, 0.5) / row.median_ns;
  return row;
}

}  // namespace

void add_bench_options(CLI::App& cmd, BenchOptions& o) {
  cmd.add_flag("--json", o.json, "Print {\"rows\": [...]} as JSON instead of a table");
  cmd.add_option("--max-nu", o.max_nu, "Largest control horizon Nu timed, in [1, 5]")
      ->capture_default_str();
  cmd.add_option("--repeats", o.repeats,
                 "Replays of each recorded experiment (2 x 10,000 steps), in [1, 20]")
      ->capture_default_str();
}

std::string check_bench_options(const BenchOptions& o) {
  if (o.max_nu < 1 || o.max_nu > 5)
    return fmt::format("--max-nu must be an integer in [1, 5] (got {})", o.max_nu);
  if (o.repeats < 1 || o.repeats > 20)
    return fmt::format("--repeats must be an integer in [1, 20] (got {})", o.repeats);
  return {};
}

int bench_command(const BenchOptions& o) {
  std::vector<Row> rows;
  for (int nu = 1; nu <= o.max_nu; ++nu) rows.push_back(measure(nu, o.repeats));
  if (o.json) {
    nlohmann::json out;
    out["rows"] = nlohmann::json::array();
    for (const Row& r : rows)
      out["rows"].push_back({{"nu", r.nu},
                             {"median_ns", r.median_ns},
                             {"p99_ns", r.p99_ns},
                             {"max_ns", r.max_ns},
                             {"nodes", r.nodes},
                             {"exhaustive_nodes", r.exhaustive_nodes},
                             {"baseline_ratio", r.baseline_ratio}});
    fmt::print("{}\n", out.dump(2));
    return 0;
  }
  fmt::print(
      "ENMPC exact search per controller step, states of the 2 m/s and 0.1 m/s experiments\n"
      "(schedule: Nu <= 2: Ts,Ts,4Ts,4Ts; Nu > 2: Nu x Ts then 4Ts,4Ts)\n\n");
  fmt::print("{:>3} {:>11} {:>11} {:>11} {:>10} {:>11} {:>9}\n", "Nu", "median ns", "p99 ns",
             "max ns", "nodes", "exhaustive", "speed-up");
  for (const Row& r : rows)
    fmt::print("{:>3} {:>11.0f} {:>11.0f} {:>11.0f} {:>10.0f} {:>11.0f} {:>8.1f}x\n", r.nu,
               r.median_ns, r.p99_ns, r.max_ns, r.nodes, r.exhaustive_nodes, r.baseline_ratio);
  fmt::print(
      "\nnodes: prediction steps per decision (mean); exhaustive: 8^Nu sequences x N steps;\n"
      "speed-up: median time of Algorithm 1 transcribed directly / median time here.\n");
  return 0;
}

}  // namespace enmpc::app
