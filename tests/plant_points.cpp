// Writes every plant sub-step point of one run (the continuous trajectory the drive-quality
// figures are computed from) as CSV, and the run's summary.json, for the independent FFT
// reference tools/harmonic_reference.py. Usage:
//   plant_points POINTS.csv SUMMARY.json [controller=TYPE] [KEY=VALUE ...]
// KEY any number key of a scenario file (docs/scenarios.md).

#include <cstdio>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "sim/metrics.hpp"
#include "sim/settings.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace {

class PointWriter final : public enmpc::sim::TraceSink, public enmpc::sim::PlantPointSink {
 public:
  explicit PointWriter(std::FILE* out) : out_(out) {
    std::fputs("t,j,n,dt,v_alpha,v_beta,i_alpha,i_beta,flux_alpha,flux_beta,speed\n", out_);
  }
  void row(const enmpc::sim::TraceRow&) override {}
  enmpc::sim::PlantPointSink* plant_points() override { return this; }
  void point(const enmpc::sim::PlantPoint& p) override {
    fmt::print(out_,
               "{:.17g},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
               p.t, p.j, p.n, p.dt, p.voltage.alpha, p.voltage.beta, p.primary_current.alpha,
               p.primary_current.beta, p.flux.alpha, p.flux.beta, p.speed);
  }

 private:
  std::FILE* out_;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace enmpc::sim;
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: plant_points POINTS.csv SUMMARY.json [controller=TYPE] [KEY=VALUE ...]\n");
    return 2;
  }
  Scenario run;
  for (int a = 3; a < argc; ++a) {
    const std::string arg = argv[a];
    const auto eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "%s: not KEY=VALUE\n", arg.c_str());
      return 2;
    }
    const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
    if (key == "controller") {
      run.controller = {value, {}};
      run.label = value;
    } else if (const NumberSetting* s = find_number(key, run)) {
      s->set(run, std::stod(value));
    } else {
      std::fprintf(stderr, "%s: not a number key of this run\n", key.c_str());
      return 2;
    }
  }
  if (std::string e = validate(run); !e.empty()) {
    std::fprintf(stderr, "%s\n", e.c_str());
    return 2;
  }
  std::FILE* out = std::fopen(argv[1], "w");
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", argv[1]);
    return 1;
  }
  PointWriter writer(out);
  const SimulationResult result = simulate(run, &writer);
  std::fclose(out);
  std::ofstream(argv[2]) << summary_json(run, result, compute_metrics(run, result)).dump(2) << "\n";
  return result.failed ? 1 : 0;
}
