#include "rt_command.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "sim/enmpc_loop.hpp"
#include <nlohmann/json.hpp>

#include "flag_checks.hpp"
#include "sim/closed_loop.hpp"
#include "sim/duration_histogram.hpp"
#include "sim/recorded_steps.hpp"
#include "sim/settings.hpp"

namespace enmpc::app {
namespace {

std::int64_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return std::int64_t(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

timespec to_timespec(std::int64_t ns) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  t.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return t;
}

// Response time (release to end of the period's work) histogram, 10 us bins up to Ts.
constexpr int kBinUs = 10;
constexpr int kBins = 11;  // [0,10) ... [90,100), >= 100 us

}  // namespace

void add_rt_options(CLI::App& cmd, RtOptions& o) {
  // The ranges of `enmpc run`'s flags of the same names (sim/settings.hpp).
  const sim::NumberSetting& duration = sim::number_setting_of_flag("--duration");
  const sim::NumberSetting& nu = sim::number_setting_of_flag("--nu");
  const sim::NumberSetting& speed = sim::number_setting_of_flag("--speed");
  const sim::NumberSetting& budget = sim::number_setting_of_key("controller.node_budget", "enmpc");
  cmd.add_option("--duration", o.duration,
                 fmt::format("Wall time to run, in {}, at least one period Ts = 100 us",
                             sim::range_text(duration)))
      ->capture_default_str()
      ->check(number_check(duration));
  cmd.add_option("--nu", o.nu,
                 fmt::format("Control horizon Nu, in {}; schedule Ts,Ts,4Ts,4Ts for Nu <= 2, "
                             "else Nu x Ts then 4Ts,4Ts",
                             sim::range_text(nu)))
      ->capture_default_str()
      ->type_name("INT")
      ->check(number_check(nu));
  cmd.add_option("--speed", o.speed,
                 fmt::format("Final speed reference w (0.2 s ramp), in {}", sim::range_text(speed)))
      ->capture_default_str()
      ->check(number_check(speed));
  cmd.add_option("--node-budget", o.node_budget,
                 fmt::format("Anytime mode: at most this many prediction steps per decision, in "
                             "{}; 0 = exact search",
                             sim::range_text(budget)))
      ->capture_default_str()
      ->type_name("INT")
      ->check(number_check(budget));
  cmd.add_flag("--fifo", o.fifo, "Run under SCHED_FIFO priority 80 (needs CAP_SYS_NICE)");
  cmd.add_flag("--json", o.json, "Print the results as JSON");
}

std::string check_rt_options(const RtOptions& o) {
  for (const auto& [flag, value] :
       {std::pair{"--duration", o.duration}, std::pair{"--nu", static_cast<double>(o.nu)},
        std::pair{"--speed", o.speed},
        std::pair{"--node-budget", static_cast<double>(o.node_budget)}}) {
    // --node-budget is ENMPC's controller.node_budget (a file key, no flag of `run`).
    const sim::NumberSetting& s =
        std::string(flag) == "--node-budget"
            ? sim::number_setting_of_key("controller.node_budget", "enmpc")
            : sim::number_setting_of_flag(flag);
    if (std::string e = sim::check_number(s, value); !e.empty())
      return fmt::format("{} {}", flag, e);
  }
  const double Ts = sim::controller_params(sim::experiment(o.speed, o.nu)).Ts;
  if (o.duration < Ts * (1 - 1e-9) || std::llround(o.duration / Ts) < 1)
    return fmt::format("--duration must cover at least one period Ts: in [{}, 3600] s (got {} s)",
                       Ts, o.duration);
  return {};
}

int rt_command(const RtOptions& o) {
  sim::Scenario scenario = sim::experiment(o.speed, o.nu);
  if (o.node_budget > 0)
    scenario.controller.set("node_budget", static_cast<double>(o.node_budget));
  const double Ts = sim::controller_params(scenario).Ts;
  const auto period_ns = static_cast<std::int64_t>(std::llround(Ts * 1e9));
  const auto periods = static_cast<long>(std::llround(o.duration / Ts));

  // Setup (may allocate, may fail without privilege): nothing of it is in the loop. The loop
  // is the simulator's (sim/closed_loop.hpp): plant, inverter, flux estimator (eq 15), ENMPC.
  sim::LimClosedLoop loop = sim::make_lim_enmpc_loop(scenario);
  // Histograms, not one value a period: memory does not grow with the duration.
  sim::DurationHistogram response, wake, compute;
  const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  // A normal thread's timer slack (50 us by default) would delay every wake-up by half a
  // period; 1 ns asks for the deadline itself.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  bool fifo = false;
  if (o.fifo) {
    sched_param sp{};
    sp.sched_priority = 80;
    fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
  }

  std::array<long, kBins> histogram{};
  long misses = 0;
  double sq_error = 0;
  std::int64_t release = now_ns() + 10 * period_ns;
  for (long k = 0; k < periods; ++k) {
    const timespec at = to_timespec(release);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) != 0) {
    }
    const std::int64_t woke = now_ns();
    loop.decide();
    const std::int64_t decided = now_ns();
    const sim::TraceRow& row = loop.apply().row;
    if (row.t >= 0.2) sq_error += (row.w - row.x.v) * (row.w - row.x.v);
    const std::int64_t done = now_ns();
    wake.add(woke - release);
    compute.add(decided - woke);
    response.add(done - release);
    ++histogram[static_cast<std::size_t>(
        std::clamp<std::int64_t>((done - release) / 1000 / kBinUs, 0, kBins - 1))];
    misses += done > release + period_ns;  // the work of period k must end by release k+1
    release += period_ns;
  }
  const long budget_steps = loop.controller().counters().budget_exhausted_steps;

  // [us]; the nearest-rank percentile (sim/percentile.hpp), to 0.1 % (duration_histogram.hpp).
  const auto pct = [](const sim::DurationHistogram& h, double q) {
    return (q >= 1 ? h.max() : h.quantile(q)) / 1e3;
  };
  const double held = std::max(0.0, o.duration - 0.2);
  const double rms = held > 0 ? std::sqrt(sq_error / (held / Ts)) : 0.0;

  if (o.json) {
    nlohmann::ordered_json out = {
        {"periods", periods},
        {"period_us", Ts * 1e6},
        {"nu", o.nu},
        {"node_budget", o.node_budget},
        {"deadline_misses", misses},
        {"budget_exhausted_steps", budget_steps},
        {"wake_latency_us",
         {{"p50", pct(wake, 0.5)}, {"p99", pct(wake, 0.99)}, {"max", pct(wake, 1)}}},
        {"controller_us",
         {{"p50", pct(compute, 0.5)}, {"p99", pct(compute, 0.99)}, {"max", pct(compute, 1)}}},
        {"response_us",
         {{"p50", pct(response, 0.5)}, {"p99", pct(response, 0.99)}, {"max", pct(response, 1)}}},
        {"histogram_bin_us", kBinUs},
        {"histogram", histogram},
        {"rms_speed_error", rms},
        {"sched_fifo", fifo},
        {"memory_locked", locked}};
    fmt::print("{}\n", out.dump(2));
  } else {
    fmt::print("enmpc rt: {} periods of {:.0f} us (Nu = {}, {}), SCHED_FIFO {}, mlockall {}\n",
               periods, Ts * 1e6, o.nu,
               o.node_budget > 0 ? fmt::format("node budget {}", o.node_budget) : "exact",
               fifo ? "on" : "off", locked ? "on" : "off");
    fmt::print("deadline misses: {} ({:.3f} %)\n", misses,
               100.0 * double(misses) / double(periods));
    fmt::print("budget exhausted: {} steps\n", budget_steps);
    fmt::print("{:<22} {:>9} {:>9} {:>9}\n", "[us]", "p50", "p99", "max");
    fmt::print("{:<22} {:>9.1f} {:>9.1f} {:>9.1f}\n", "wake-up latency", pct(wake, 0.5),
               pct(wake, 0.99), pct(wake, 1));
    fmt::print("{:<22} {:>9.1f} {:>9.1f} {:>9.1f}\n", "controller step", pct(compute, 0.5),
               pct(compute, 0.99), pct(compute, 1));
    fmt::print("{:<22} {:>9.1f} {:>9.1f} {:>9.1f}\n", "release -> work done", pct(response, 0.5),
               pct(response, 0.99), pct(response, 1));
    fmt::print("response-time histogram (release -> controller + plant done):\n");
    for (int b = 0; b < kBins; ++b) {
      const std::string label = b + 1 < kBins
                                    ? fmt::format("[{:3}, {:3}) us", b * kBinUs, (b + 1) * kBinUs)
                                    : fmt::format(">= {} us   ", b * kBinUs);
      fmt::print("  {} {:>9}\n", label, histogram[static_cast<std::size_t>(b)]);
    }
    fmt::print("rms speed error after the ramp: {:.5f} m/s\n", rms);
  }
  return misses > 0 ? 1 : 0;
}

}  // namespace enmpc::app
