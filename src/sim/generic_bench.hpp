#pragma once
// Speed and pruning of the generic ENMPC search on the LIM fed by the three-level NPC inverter
// (`enmpc bench --converter npc3`, docs/converters.md), on LIM states recorded in closed loop.
// The recording is of the LIM and the two-level inverter (record_steps), so each state is
// paired with the NPC twin of the recorded two-level state as u(k-1) (a leg at 1 -> +1, at
// 0 -> -1) and a neutral-point voltage spread evenly over +-5 V. The states are replayed in
// order, J_opt seeded by the previous optimum shifted by one, as the controller does in the
// loop. Percentiles are the caller's (one definition for the project, sim/percentile.hpp).

#include <array>
#include <chrono>
#include <cstdint>
#include <vector>

#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/control/generic_search.hpp"
#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc/model/lim_machine.hpp"

namespace enmpc::sim {

struct GenericBenchRow {
  int nu = 0;
  std::vector<double> ns;       // wall time of each decision [ns], repeats x steps
  double nodes = 0;             // prediction steps per decision, mean
  double exhaustive_nodes = 0;  // 27^Nu N: every sequence predicted from scratch
};

// The NPC state with each leg at +1 where the two-level state has 1 and at -1 where it has 0.
inline SwitchIndex npc3_twin(SwitchIndex two_level) {
  const SwitchVector s = kSwitchStates[two_level < kSwitchStateCount ? two_level : kZeroLow];
  return npc3_index({static_cast<std::int8_t>(2 * s.u1 - 1), static_cast<std::int8_t>(2 * s.u2 - 1),
                     static_cast<std::int8_t>(2 * s.u3 - 1)});
}

// `Step` is a recorded controller input (sim::RecordedStep or bench::RecordedStep: fields
// input.measured, input.w, integral_error, previous). `params` are the recording's controller
// settings (Nu, schedule, weights; formulation paper); Vdc is params.vdc.
template <typename Step>
GenericBenchRow measure_generic_search(const std::vector<Step>& steps,
                                       const EnmpcParams<double>& params, int repeats,
                                       double neutral_point_weight = 100.0,
                                       double capacitance = 1e-3) {
  using Clock = std::chrono::steady_clock;
  GenericBenchRow row;
  row.nu = params.control_horizon;
  GenericSearch<LimMachine<double>, Npc3Converter<double>> search;
  if (steps.empty() || repeats < 1 ||
      search.configure(params, LimMachine<double>(params.model),
                       Npc3Converter<double>({params.vdc, capacitance}),
                       neutral_point_weight) != Error::kNone)
    return row;
  row.exhaustive_nodes = static_cast<double>(search.exhaustive_nodes());
  row.ns.reserve(steps.size() * static_cast<std::size_t>(repeats));
  const int nu = params.control_horizon;
  const bool measured_load = params.load_knowledge == LoadKnowledge::kMeasured;
  std::uint64_t nodes = 0;
  for (int r = 0; r < repeats; ++r) {
    std::array<SwitchIndex, kMaxControlHorizon> optimum{};
    bool has_optimum = false;
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const Step& s = steps[k];
      const Npc3Converter<double>::State converter{-5.0 + 10.0 * double(k % 101) / 100.0};
      std::array<SwitchIndex, kMaxControlHorizon> seed{};
      for (int j = 0; j < nu; ++j) seed[j] = optimum[j + 1 < nu ? j + 1 : nu - 1];
      const auto t0 = Clock::now();
      const SearchOutcome<double> out =
          search.solve(s.input.measured, converter, s.integral_error, npc3_twin(s.previous),
                       s.input.w.data(), measured_load ? s.input.load_force : 0.0,
                       has_optimum ? seed.data() : nullptr, kUnlimitedNodes);
      const auto t1 = Clock::now();
      row.ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
      nodes += out.nodes;
      has_optimum = out.found;
      optimum = out.sequence;
    }
  }
  row.nodes = static_cast<double>(nodes) / static_cast<double>(row.ns.size());
  return row;
}

}  // namespace enmpc::sim
