#include "opp_search.hpp"

#include <cmath>
#include <numbers>
#include <optional>

#include "carrier_pwm.hpp"
#include "harmonic_flux.hpp"

namespace enmpc::sim::opp {
namespace {

constexpr double kPi = std::numbers::pi;

bool better(const std::optional<OppSolution>& candidate, const std::optional<OppSolution>& best) {
  return candidate && (!best || candidate->flux_distortion < best->flux_distortion);
}

}  // namespace

std::vector<PulsePattern> opp_seeds(int d, double m) {
  std::vector<PulsePattern> seeds;
  const double ratio = pulse_number(d);
  for (CarrierReference kind : {CarrierReference::kSpaceVector, CarrierReference::kSine})
    for (int polarity : {1, -1}) {
      std::vector<double> angles = carrier_crossings(kind, m, 0.0, ratio, polarity, 0.0, kPi / 2);
      if (static_cast<int>(angles.size()) != d) continue;
      const double early = kPi / (8 * ratio);  // inside the first carrier piece
      const int first =
          carrier_reference(kind, m, 0.0, early) > carrier_value(ratio, polarity, early) ? 1 : -1;
      seeds.push_back({first, angles});
    }
  for (int first : {1, -1}) {
    PulsePattern even{first, {}};
    for (int i = 1; i <= d; ++i) even.angles.push_back(i * kPi / (2 * (d + 1)));
    seeds.push_back(even);
  }
  return seeds;
}

std::vector<OppSolution> optimal_pulse_patterns(int d, const std::vector<double>& m_grid,
                                                const std::vector<OppSolution>& fewer,
                                                OppSolver& solver) {
  const std::size_t count = m_grid.size();
  std::vector<std::optional<OppSolution>> best(count);
  const PulsePattern six_step{1, std::vector<double>(static_cast<std::size_t>(d), kPi / 2)};
  for (std::size_t j = 0; j < count; ++j) {
    const double m = m_grid[j];
    if (m >= kSixStepFundamental - 1e-12) {  // only six-step reaches 4/π
      best[j] = OppSolution{six_step, flux_distortion(six_step)};
      continue;
    }
    for (const PulsePattern& seed : opp_seeds(d, m))
      if (auto s = solver.solve(m, seed); better(s, best[j])) best[j] = s;
    if (fewer.size() == count) {
      PulsePattern added = fewer[j].pattern;
      added.angles.push_back(kPi / 2);
      if (auto s = solver.solve(m, added); better(s, best[j])) best[j] = s;
    }
  }
  const auto continue_from = [&](std::size_t j, std::size_t from) {
    if (!best[from] || m_grid[j] >= kSixStepFundamental - 1e-12) return;
    if (auto s = solver.solve(m_grid[j], best[from]->pattern); better(s, best[j])) best[j] = s;
  };
  {  // one pass each way
    for (std::size_t j = 1; j < count; ++j) continue_from(j, j - 1);
    for (std::size_t j = count - 1; j-- > 0;) continue_from(j, j + 1);
  }
  std::vector<OppSolution> out;
  for (std::size_t j = 0; j < count; ++j)
    out.push_back(best[j] ? *best[j] : OppSolution{{1, {}}, std::nan("")});
  return out;
}

}  // namespace enmpc::sim::opp
