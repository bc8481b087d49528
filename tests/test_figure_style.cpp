// The figures' shared style and the machine's words on their axes (sim/figure_style.hpp,
// sim/plot_script.hpp), on the text of the gnuplot scripts: colours follow the controller,
// never the order; limit lines lie inside their frames; a PMSM gets rad/s, N m and no flux
// limit. One test draws a script with gnuplot to check what only its data decide.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "sim/figure_style.hpp"
#include "sim/plot_script.hpp"
#include "sim/plugin_registry.hpp"

namespace enmpc::sim {
namespace {

namespace fs = std::filesystem;

Scenario with_controller(const std::string& type, const std::string& label) {
  Scenario s;
  s.duration = 1.0;
  s.label = label;
  s.controller = PluginSettings{type, {}};
  return s;
}

PlotRun plotted(const Scenario& s) {
  return {s.label, s.label, s, 1, 5000};
}

// The `lc rgb '#rrggbb'` of the curve titled `label` in the speed figure.
std::string curve_colour(const std::string& script, const std::string& label) {
  const std::regex curve("using 1:3 with lines [^\\n]*?lc rgb '(#[0-9a-f]{6})' title '" + label +
                         "' noenhanced");
  std::smatch m;
  return std::regex_search(script, m, curve) ? m[1].str() : "";
}

TEST(FigureStyle, AControllersColourIsItsTypesWhateverTheOrderOfTheRuns) {
  const Scenario foc = with_controller("foc", "FOC"), enmpc = with_controller("enmpc", "ENMPC"),
                 dtc = with_controller("dtc", "DTC");
  const std::string a = plot_script("figures", "t", {plotted(foc), plotted(enmpc), plotted(dtc)});
  const std::string b = plot_script("figures", "t", {plotted(dtc), plotted(enmpc), plotted(foc)});
  for (const auto& [label, type] : {std::pair{"FOC", "foc"}, {"ENMPC", "enmpc"}, {"DTC", "dtc"}}) {
    const std::string colour = controller_colour({type, ""});
    EXPECT_EQ(curve_colour(a, label), colour) << label;
    EXPECT_EQ(curve_colour(b, label), colour) << label;
  }
  // Four distinct colours for the four controllers of the paper's figures.
  const std::vector<std::string> four = {
      controller_colour({"enmpc", ""}), controller_colour({"dtc", ""}),
      controller_colour({"foc", ""}), controller_colour({"lmpc", ""})};
  for (std::size_t i = 0; i < four.size(); ++i)
    for (std::size_t k = i + 1; k < four.size(); ++k) EXPECT_NE(four[i], four[k]);
  // ENMPC's default formulation is "paper": the same colour whether it is named or not.
  Scenario paper = enmpc;
  paper.controller.set("formulation", "paper");
  EXPECT_EQ(controller_kind(paper), controller_kind(enmpc));
}

TEST(FigureStyle, ASecondRunOfTheSameKindKeepsTheHueInAnotherShadeAndDash) {
  EXPECT_EQ(kind_repeats({{"enmpc", ""}, {"dtc", ""}, {"enmpc", ""}, {"enmpc", "tradeoff"}}),
            (std::vector<int>{0, 0, 1, 0}));
  EXPECT_NE(controller_colour({"enmpc", ""}, 1), controller_colour({"enmpc", ""}, 0));
  EXPECT_NE(series_style({"enmpc", ""}, 1), series_style({"enmpc", ""}, 0));
  // A controller the table does not list keeps one colour, from its name alone.
  EXPECT_EQ(controller_colour({"future-mpc", ""}), controller_colour({"future-mpc", ""}));
  EXPECT_EQ(controller_colour({"future-mpc", ""}).size(), 7u);
}

// Every `set yrange [0:TOP<*]` of the limits figure, in order (flux, current; twice: PNG, SVG).
std::vector<double> limit_tops(const std::string& script) {
  std::vector<double> tops;
  const std::regex range("set yrange \\[0:([0-9.e+-]+)<\\*\\]");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), range);
       it != std::sregex_iterator(); ++it)
    tops.push_back(std::stod((*it)[1].str()));
  return tops;
}

TEST(FigureStyle, EveryLimitOfTheRunsIsDrawnInsideItsFrame) {
  Scenario tight = with_controller("enmpc", "ENMPC 0.2 Wb limit");
  tight.controller.set("flux_max", 0.2);
  ASSERT_EQ(effective_limits(tight).flux_max, 0.2);
  PlotRun nominal = plotted(with_controller("enmpc", "ENMPC"));
  const std::string script = plot_script("figures", "t", {nominal, plotted(tight)});
  EXPECT_NE(script.find("0.45 with lines"), std::string::npos);
  EXPECT_NE(script.find("0.2 with lines"), std::string::npos);
  EXPECT_NE(script.find("50 with lines"), std::string::npos);
  std::vector<double> tops = limit_tops(script);
  ASSERT_EQ(tops.size(), 4u) << script;
  EXPECT_GT(tops[0], 0.45 * 1.05);
  EXPECT_GT(tops[1], 50 * 1.05);
  // A run above its limit: the frame reaches beyond its peak.
  nominal.peak_flux = 0.7;
  nominal.peak_current = 80;
  tops = limit_tops(plot_script("figures", "t", {nominal}));
  ASSERT_EQ(tops.size(), 4u);
  EXPECT_GT(tops[0], 0.7);
  EXPECT_GT(tops[1], 80);
}

TEST(FigureStyle, APmsmRunIsDrawnInItsOwnUnitsWithoutTheLimsFluxLimit) {
  Scenario pmsm = with_controller("foc", "FOC");
  select_machine(pmsm, "pmsm");
  const std::string script = plot_script("figures", "t", {plotted(pmsm)});
  EXPECT_NE(script.find("'speed [rad/s]'"), std::string::npos);
  EXPECT_NE(script.find("'torque [N m]'"), std::string::npos);
  EXPECT_NE(script.find("stator flux"), std::string::npos);
  EXPECT_EQ(script.find("m/s"), std::string::npos);
  EXPECT_EQ(script.find("secondary"), std::string::npos);
  EXPECT_EQ(script.find("0.45"), std::string::npos);
  EXPECT_EQ(script.find("Wb'"), std::string::npos);  // no "limit ... Wb" line
  const std::string lim = plot_script("figures", "t", {plotted(with_controller("foc", "FOC"))});
  EXPECT_NE(lim.find("'speed [m/s]'"), std::string::npos);
  EXPECT_NE(lim.find("'force [N]'"), std::string::npos);
  EXPECT_NE(lim.find("title 'limit 0.45 Wb'"), std::string::npos);
}

TEST(FigureStyle, MetricAxesAreWordsWithTheMachinesUnits) {
  const MachineAxes lim = machine_axes("lim"), pmsm = machine_axes("pmsm");
  EXPECT_TRUE(lim.flux_limited);
  EXPECT_FALSE(pmsm.flux_limited);
  EXPECT_EQ(metric_axis_label("rms_speed_error", lim), "rms speed error [m/s]");
  EXPECT_EQ(metric_axis_label("rms_speed_error", pmsm), "rms speed error [rad/s]");
  EXPECT_EQ(metric_axis_label("transitions_per_s", lim), "leg transitions [1/s]");
  EXPECT_EQ(metric_axis_label("max_flux", pmsm), "peak stator flux [Wb]");
  EXPECT_EQ(metric_axis_label("harmonic_current_vs_opp", lim),
            "harmonic current / optimal pulse pattern's");
}

TEST(FigureStyle, ThePapersRateIsDrawnInTheColourOfItsRun) {
  const Scenario dtc = with_controller("dtc", "DTC 100 us");
  PlotNotes notes;
  notes.paper_rates = {{"DTC 100 us", "paper, DTC: 51014 /s", 51014}};
  const std::string script = plot_script(
      "figures", "t", {plotted(with_controller("enmpc", "ENMPC")), plotted(dtc)}, notes);
  EXPECT_NE(script.find("51014 with lines " + paper_value_style(controller_colour({"dtc", ""})) +
                        " title 'paper, DTC: 51014 /s'"),
            std::string::npos)
      << script;
  EXPECT_EQ(plot_script("figures", "t", {plotted(dtc)}).find("51014"), std::string::npos);
}

// With gnuplot: a trace whose speed goes negative in a single row, which the thinned speed
// curve skips, still gets a speed axis down to it and the reverse-travel label; a start-up
// force spike is clipped and named rather than setting the scale.
TEST(FigureStyle, ReverseTravelInOneRowIsInTheSpeedFrame) {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  const fs::path dir =
      fs::temp_directory_path() / ("enmpc_figure_style_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "run");
  fs::create_directories(dir / "figures");
  Scenario s = with_controller("enmpc", "run");
  const long rows = step_count(s);
  {
    std::ofstream trace(dir / "run" / "trace.csv");
    trace << "t,w,v,i_alpha,i_beta,lambda_alpha,lambda_beta,lambda_alpha_est,lambda_beta_est,u1,"
             "u2,u3,F_e,F_L\n";
    for (long k = 0; k < rows; ++k) {
      const double t = static_cast<double>(k) * 1e-4, w = std::min(t / 0.2, 1.0) * 2;
      const double v = k == 1 ? -0.5 : w;  // row 1: thinned out of the curve (every 2::1)
      const double force = k == 3 ? 5000 : 400;
      trace << t << ',' << w << ',' << v << ",10,0,0.2,0,0.2,0,1,0,0," << force << ",350\n";
    }
    std::ofstream switching(dir / "run" / "switching.csv");
    switching << "t,transitions_per_s\n0,1000\n0.5,2000\n";
  }
  ASSERT_GT(rows / 5000, 1);  // the full-range curves are thinned
  PlotRun run = plotted(s);
  run.dir = "run";
  { std::ofstream(dir / "figures" / "plots.gp") << plot_script("figures", "T", {run}); }
  const std::string command =
      "cd " + dir.string() + " && gnuplot figures/plots.gp >" + (dir / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::ifstream in(dir / "figures" / "speed.svg");
  const std::string svg{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_NE(svg.find("reverse travel: lowest speed -0.5 m/s"), std::string::npos);
  std::ifstream force_in(dir / "figures" / "force.svg");
  const std::string force{std::istreambuf_iterator<char>(force_in),
                          std::istreambuf_iterator<char>()};
  EXPECT_NE(force.find("start-up peak 5000 N clipped"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace enmpc::sim
