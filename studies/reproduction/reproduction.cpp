#include "reproduction.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <fmt/args.h>
#include <fmt/format.h>

#include "sim/comparison.hpp"
#include "sim/table_text.hpp"

namespace enmpc::study {
namespace {

// The paper's experiments, in the order of its figures (the page has one section each).
const char* const kFigures[] = {"fig3_high_speed", "fig4_low_speed",        "fig5_rs_plus50",
                                "fig5_rs_minus50", "fig6_switching_weight", "fig7_constraints"};

// The named values of the page. A name asked for twice is a defect of this file.
class PageValues {
 public:
  template <typename T>
  void set(const std::string& name, const T& value) {
    if (!names_.insert(name).second) throw std::logic_error("page value set twice: " + name);
    store_.push_back(fmt::arg(name.c_str(), value));
  }

  // `page_template` formatted; "" and `error` if it names a value that is not set (checked
  // first, so the message can name it) or fmt refuses it.
  std::string format(const std::string& page_template, std::string& error) const {
    for (std::size_t at = page_template.find('{'); at != std::string::npos;
         at = page_template.find('{', at)) {
      if (at + 1 < page_template.size() && page_template[at + 1] == '{') {
        at += 2;  // a literal brace
        continue;
      }
      const std::size_t end = page_template.find_first_of(":}", at + 1);
      const std::string name = page_template.substr(at + 1, end - at - 1);
      if (!names_.count(name)) {
        error = fmt::format("the page template asks for {{{}}}, which is not measured", name);
        return {};
      }
      at = end;
    }
    try {
      return fmt::vformat(page_template, store_);
    } catch (const fmt::format_error& e) {
      error = fmt::format("the page template cannot be formatted: {}", e.what());
      return {};
    }
  }

 private:
  std::set<std::string> names_;
  fmt::dynamic_format_arg_store<fmt::format_context> store_;
};

const sim::Metrics& metrics_of(const Reproduction& r, const std::string& scenario,
                               const std::string& label) {
  for (const app::RunOutcome& run : r.outcomes.at(scenario).runs)
    if (run.scenario.label == label) return run.metrics;
  throw std::logic_error(fmt::format("{} has no run labelled '{}'", scenario, label));
}

const Probe& probe_of(const Reproduction& r, const std::string& study, const std::string& label) {
  for (const Probe& p : r.probes.at(study))
    if (p.label == label) return p;
  throw std::logic_error(fmt::format("the {} probes have no run labelled '{}'", study, label));
}

std::string seconds(double t) {
  return !(t >= 0) ? "never" : fmt::format("{:.3f} s", t);  // never: NaN (sim::kNever)
}
std::string percent_less(double ours, double theirs) {
  if (!(theirs > 0)) return "n/a";
  return fmt::format("{:.0f} %", 100.0 * (1.0 - ours / theirs));
}

std::string probe_table(const std::vector<Probe>& probes) {
  std::string t =
      "| run | transitions/s | state changes/s | rms error [m/s] | max error [m/s] | settle start "
      "| settle load | max flux [Wb] | max current [A] | flux estimate error [Wb] | mean step "
      "[ns] |\n|---|---|---|---|---|---|---|---|---|---|---|";
  for (const Probe& p : probes) {
    const sim::Metrics& m = p.metrics;
    t += fmt::format(
        "\n| {} | {:.0f} | {:.0f} | {:.4f} | {:.4f} | {} | {} | {:.3f} | {:.1f} | {:.4f} | {:.0f} "
        "|",
        p.label, m.transitions_per_s, m.state_changes_per_s, m.rms_speed_error, m.max_speed_error,
        seconds(m.settling_time_start), seconds(m.settling_time_load), m.max_flux, m.max_current,
        m.max_flux_estimate_error, m.controller_ns.mean_ns);
  }
  return t;
}

// Tracking that a drive engineer would accept: the run tracks (docs/metrics.md, no roll-back
// beyond reverse_travel_max) and its rms error after the ramp is below 1 cm/s.
bool tracks(const sim::Metrics& m) {
  return m.tracking && m.rms_speed_error < 0.01 && m.max_speed_error < 0.1;
}

std::string figure_block(const Reproduction& r, const std::string& name) {
  const auto plotted = r.plotted.find(name);
  if (plotted == r.plotted.end() || !plotted->second)
    return "(figures not drawn: gnuplot failed, see the error `enmpc-reproduce` printed)";
  std::string text;
  for (const char* figure : {"speed", "force", "currents", "limits", "switching"})
    text += fmt::format("{}![{} {}](figures/{}/{}.png)", text.empty() ? "" : "\n", name, figure,
                        name, figure);
  return text;
}

// {<scenario>_title}, {<scenario>_table} (its comparison table) and {<scenario>_figures}.
void set_figure_sections(const Reproduction& r, PageValues& v) {
  for (const char* name : kFigures) {
    const sim::ScenarioFile& file = r.files.at(name);
    v.set(std::string(name) + "_title", sim::markdown_cell(file.title));
    std::string table = sim::comparison_markdown(file, r.outcomes.at(name).comparison());
    table.erase(0, table.find('\n') + 2);  // drop the table's own heading
    if (!table.empty() && table.back() == '\n') table.pop_back();
    v.set(std::string(name) + "_table", table);
    v.set(std::string(name) + "_figures", figure_block(r, name));
  }
}

// The claims table: the paper's numbers beside ours.
void set_claims(const Reproduction& r, PageValues& v) {
  const sim::Metrics& e2 = metrics_of(r, "fig3_high_speed", "ENMPC");
  const sim::Metrics& d2 = metrics_of(r, "fig3_high_speed", "DTC 100 us");
  const sim::Metrics& d2fast = metrics_of(r, "fig3_high_speed", "DTC 10 us narrow bands");
  const sim::Metrics& e01 = metrics_of(r, "fig4_low_speed", "ENMPC");
  const sim::Metrics& d01 = metrics_of(r, "fig4_low_speed", "DTC 100 us");
  const sim::Metrics& d01fast = metrics_of(r, "fig4_low_speed", "DTC 10 us narrow bands");
  v.set("enmpc_2_transitions", e2.transitions_per_s);
  v.set("enmpc_2_state_changes", e2.state_changes_per_s);
  v.set("enmpc_2_device_switchings", 2 * e2.transitions_per_s);
  v.set("enmpc_2_settle_start", seconds(e2.settling_time_start));
  v.set("enmpc_2_settle_load", seconds(e2.settling_time_load));
  v.set("dtc_2_transitions", d2.transitions_per_s);
  v.set("dtc_2_fast_transitions", d2fast.transitions_per_s);
  v.set("dtc_2_settle_start", seconds(d2.settling_time_start));
  v.set("dtc_2_settle_load", seconds(d2.settling_time_load));
  v.set("dtc_2_rms", d2.rms_speed_error);
  v.set("reduction_2_fast", percent_less(e2.transitions_per_s, d2fast.transitions_per_s));
  v.set("reduction_2", percent_less(e2.transitions_per_s, d2.transitions_per_s));
  v.set("enmpc_01_transitions", e01.transitions_per_s);
  v.set("enmpc_01_rms", e01.rms_speed_error);
  v.set("reduction_01_fast", percent_less(e01.transitions_per_s, d01fast.transitions_per_s));
  v.set("reduction_01", percent_less(e01.transitions_per_s, d01.transitions_per_s));
  v.set("enmpc_pj1e4_transitions",
        metrics_of(r, "fig6_switching_weight", "ENMPC Pj=10000").transitions_per_s);

  // The fewest transitions of any ENMPC run at 2 m/s that still tracks.
  const Probe* fewest = nullptr;
  for (const char* study : {"pj", "variants", "vdc"})
    for (const Probe& p : r.probes.at(study))
      if (p.scenario.reference.points().back().value == 2.0 && tracks(p.metrics) &&
          (!fewest || p.metrics.transitions_per_s < fewest->metrics.transitions_per_s))
        fewest = &p;
  v.set("fewest_tracking_transitions",
        fewest ? fewest->metrics.transitions_per_s : e2.transitions_per_s);
  v.set("fewest_tracking_label", fewest ? fewest->label : "the paper's settings");

  const sim::Metrics& wide =
      probe_of(r, "dtc", "2 m/s, Ts = 100 us, 150 N / 0.01 Wb bands").metrics;
  v.set("dtc_2_wide_settle_start", seconds(wide.settling_time_start));
  v.set("dtc_2_wide_settle_load", seconds(wide.settling_time_load));

  double flux = 0, current = 0;
  long violations = 0;
  for (const char* name :
       {"fig3_high_speed", "fig4_low_speed", "fig6_switching_weight", "fig7_constraints"})
    for (const app::RunOutcome& run : r.outcomes.at(name).runs)
      if (run.scenario.controller.type == "enmpc") {
        flux = std::max(flux, run.metrics.max_flux);
        current = std::max(current, run.metrics.max_current);
        violations += run.metrics.constraint_violations;
      }
  v.set("enmpc_peak_flux", flux);
  v.set("enmpc_peak_current", current);
  v.set("enmpc_violations", violations);

  const auto step_us = [&](const char* label) {
    return probe_of(r, "variants", label).metrics.controller_ns.mean_ns / 1000;
  };
  v.set("step_us_nu1", step_us("2 m/s, paper's settings (Nu = 1)"));
  v.set("step_us_single_rate", step_us("2 m/s, one model: 10 steps of Ts"));
  v.set("step_us_nu2", step_us("2 m/s, Nu = 2"));
}

// Fig. 5: eq (15) against the drift-safe estimate and the true flux, and ENMPC beside the MPC
// of [10] (docs/lmpc.md) and DTC, each with Rs +-50 %: {rs_plus_rms}, {fig5_lmpc_rms_minus}, ...
void set_rs_mismatch(const Reproduction& r, PageValues& v) {
  const sim::Metrics& plus = metrics_of(r, "fig5_rs_plus50", "ENMPC eq 15");
  const sim::Metrics& minus = metrics_of(r, "fig5_rs_minus50", "ENMPC eq 15");
  const sim::Metrics& plus_safe = metrics_of(r, "fig5_rs_plus50", "ENMPC drift-safe estimator");
  const sim::Metrics& minus_safe = metrics_of(r, "fig5_rs_minus50", "ENMPC drift-safe estimator");
  v.set("rs_plus_rms", plus.rms_speed_error);
  v.set("rs_minus_rms", minus.rms_speed_error);
  v.set("rs_plus_flux_error", plus.max_flux_estimate_error);
  v.set("rs_minus_flux_error", minus.max_flux_estimate_error);
  v.set("rs_plus_safe_rms", plus_safe.rms_speed_error);
  v.set("rs_minus_safe_rms", minus_safe.rms_speed_error);
  v.set("rs_plus_safe_flux_error", plus_safe.max_flux_estimate_error);
  v.set("rs_minus_safe_flux_error", minus_safe.max_flux_estimate_error);
  v.set("rs_minus_true_rms", metrics_of(r, "fig5_rs_minus50", "ENMPC true flux").rms_speed_error);
  double crossover = 0;
  for (const app::RunOutcome& run : r.outcomes.at("fig5_rs_plus50").runs)
    if (run.scenario.label == "ENMPC drift-safe estimator")
      crossover = run.scenario.controller.number_or("flux_crossover", 300);
  v.set("rs_safe_crossover", crossover);

  for (const auto& [key, label] :
       {std::pair{"enmpc", "ENMPC drift-safe estimator"}, std::pair{"lmpc", "MPC of [10]"},
        std::pair{"dtc", "DTC 100 us"}}) {
    const sim::Metrics& p = metrics_of(r, "fig5_rs_plus50", label);
    const sim::Metrics& m = metrics_of(r, "fig5_rs_minus50", label);
    v.set(fmt::format("fig5_{}_rms_plus", key), p.rms_speed_error);
    v.set(fmt::format("fig5_{}_rms_minus", key), m.rms_speed_error);
    v.set(fmt::format("fig5_{}_transitions_plus", key), p.transitions_per_s);
    v.set(fmt::format("fig5_{}_transitions_minus", key), m.transitions_per_s);
    v.set(fmt::format("fig5_{}_step_us", key),
          (p.controller_ns.mean_ns + m.controller_ns.mean_ns) / 2 / 1000);
  }
}

// The measured causes: the probe tables ({table_pj}, ...) and the figures quoted beside them.
void set_causes(const Reproduction& r, PageValues& v) {
  for (const char* study : {"pj", "variants", "vdc", "lockout", "dtc", "foc", "crossover"})
    v.set(std::string("table_") + study, probe_table(r.probes.at(study)));

  double least = -1;
  std::string least_label;
  for (const Probe& p : r.probes.at("pj"))
    if (tracks(p.metrics) && (least < 0 || p.metrics.transitions_per_s < least)) {
      least = p.metrics.transitions_per_s;
      least_label = p.label;
    }
  v.set("pj_fewest_tracking_transitions", least);
  v.set("pj_fewest_tracking_label", least_label);

  const sim::Metrics& narrow =
      probe_of(r, "dtc", "2 m/s, Ts = 100 us, 20 N / 0.002 Wb bands").metrics;
  v.set("dtc_2_narrow_transitions", narrow.transitions_per_s);
  v.set("dtc_2_narrow_rms", narrow.rms_speed_error);

  // FOC at 5 kHz against the ENMPC run of the P_j sweep that tracks at least as well with the
  // fewest transitions. With --quick no run may qualify: then one sentence says so.
  const sim::Metrics& foc5 = probe_of(r, "foc", "2 m/s, carrier 5 kHz").metrics;
  const Probe* best = nullptr;
  for (const Probe& p : r.probes.at("pj"))
    if (p.metrics.rms_speed_error <= foc5.rms_speed_error &&
        p.metrics.max_speed_error <= foc5.max_speed_error &&
        (!best || p.metrics.transitions_per_s < best->metrics.transitions_per_s))
      best = &p;
  const sim::Metrics& foc5_then =
      probe_of(r, "foc", "2 m/s, carrier 5 kHz, Kp = 1076, Ki = 111,200").metrics;
  v.set("foc5_then_rms", foc5_then.rms_speed_error);
  v.set("foc5_rms", foc5.rms_speed_error);
  v.set("foc5_max", foc5.max_speed_error);
  v.set("foc5_transitions", foc5.transitions_per_s);
  v.set("foc5_enmpc_match",
        best ? fmt::format("ENMPC matches or beats that error at {:.0f} transitions/s ({}), {} "
                           "fewer",
                           best->metrics.transitions_per_s, best->label,
                           percent_less(best->metrics.transitions_per_s, foc5.transitions_per_s))
             : std::string("No ENMPC run in the P_j sweep tracks as well"));
}

}  // namespace

std::string reproduction_page(const Reproduction& r, const std::string& page_template,
                              std::string& error) {
  PageValues v;
  v.set("quick_note", r.quick ? std::string("**This page was made with `--quick` (50 ms runs): its "
                                            "figures are not the paper's experiments.**\n\n")
                              : std::string());
  set_claims(r, v);
  set_rs_mismatch(r, v);
  set_figure_sections(r, v);
  set_causes(r, v);
  return v.format(page_template, error);
}

}  // namespace enmpc::study
