// Sweep specs, their expansion, the store's CSV and Pareto extraction, against counts worked
// out by hand and a brute-force dominance check.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "sim/enmpc_loop.hpp"
#include "sim/one_line.hpp"
#include "sim/settings.hpp"
#include "sim/sweep_pareto.hpp"
#include "sim/sweep_random.hpp"
#include "sim/sweep_record.hpp"
#include "sim/sweep_spec.hpp"
#include "sim/sweep_store.hpp"
#include "sim/table_text.hpp"

namespace {

using namespace enmpc::sim;

// The value a point's run resolves for full key `key` (the plug-in's default where not given);
// 0 for a key its plug-ins do not have.
double value_of(const SweepPoint& p, const std::string& key) {
  const NumberSetting* s = find_number(key, p.scenario);
  return s ? s->get(p.scenario) : 0.0;
}

const char* kBase = R"(
[base]
duration = 0.01
[[base.controller]]
type = "enmpc"
label = "ENMPC"
[[base.controller]]
type = "dtc"
label = "DTC"
[[base.controller]]
type = "foc"
label = "FOC"
)";

SweepSpec parsed(const std::string& extra) {
  SweepSpec spec;
  std::string error;
  EXPECT_TRUE(parse_sweep_spec(extra + kBase, "spec.toml", spec, error)) << error;
  return spec;
}

std::string refused(const std::string& text) {
  SweepSpec spec;
  std::string error;
  EXPECT_FALSE(parse_sweep_spec(text, "spec.toml", spec, error)) << text;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  return error;
}

std::string refused_with(const std::string& extra) {
  return refused(extra + kBase);
}

TEST(SweepSpec, GridCountsPerControllerFamily) {
  const SweepSpec spec = parsed(R"(
[[axis]]
key = "controller.pj"
logspace = [1e-3, 1e3, 7]
[[axis]]
key = "controller.nu"
values = [1, 2, 3]
[[axis]]
key = "controller.period"
values = [10e-6, 25e-6, 50e-6, 100e-6]
[[axis]]
key = "controller.force_band"
linspace = [10, 50, 3]
[[axis]]
key = "controller.carrier_frequency"
values = [2000, 5000, 10000]
[[axis]]
key = "vdc"
values = [380, 420]
)");
  // ENMPC 7 x 3 x 2, DTC 4 x 3 x 2, FOC 3 x 2.
  ASSERT_EQ(spec.families.size(), 3u);
  EXPECT_EQ(spec.families[0].designs, 42);
  EXPECT_EQ(spec.families[1].designs, 24);
  EXPECT_EQ(spec.families[2].designs, 6);
  EXPECT_EQ(spec.points, 72);
  // Logspace ends exact, decades between; last axis fastest.
  const SweepPoint p0 = sweep_point(spec, 0), p1 = sweep_point(spec, 1), p6 = sweep_point(spec, 6);
  EXPECT_EQ(value_of(p0, "controller.pj"), 1e-3);
  EXPECT_EQ(p0.scenario.vdc, 380);
  EXPECT_EQ(p1.scenario.vdc, 420);
  EXPECT_EQ(value_of(p6, "controller.pj"), 1e-2);
  EXPECT_EQ(value_of(p6, "controller.nu"), 1);
  EXPECT_EQ(value_of(sweep_point(spec, 41), "controller.pj"), 1e3);
  EXPECT_EQ(value_of(sweep_point(spec, 41), "controller.nu"), 3);
  const SweepPoint dtc = sweep_point(spec, 42 + 23);
  EXPECT_EQ(dtc.scenario.label, "DTC");
  EXPECT_EQ(value_of(dtc, "controller.period"), 100e-6);
  EXPECT_EQ(value_of(dtc, "controller.force_band"), 50);
  EXPECT_EQ(value_of(sweep_point(spec, 42 + 2), "controller.force_band"), 30);
  // Every point distinct within a family.
  std::set<std::string> seen;
  SweepColumns columns = sweep_columns(spec);
  for (long id = 0; id < spec.points; ++id) {
    const SweepPoint p = sweep_point(spec, id);
    seen.insert(std::to_string(p.family) + ":" + std::to_string(value_of(p, "controller.pj")) +
                ":" + std::to_string(value_of(p, "controller.nu")) + ":" +
                std::to_string(value_of(p, "controller.period")) + ":" +
                std::to_string(value_of(p, "controller.force_band")) + ":" +
                std::to_string(value_of(p, "controller.carrier_frequency")) + ":" +
                std::to_string(p.scenario.vdc));
  }
  EXPECT_EQ(seen.size(), 72u);
  EXPECT_EQ(check_points(spec), "");
}

TEST(SweepSpec, ZipPairsAxesAndRefusesUnequalLengths) {
  const SweepSpec spec = parsed(R"(
mode = "zip"
[[axis]]
key = "controller.pj"
controller = "ENMPC"
values = [1, 10, 100]
[[axis]]
key = "controller.Q"
values = [1e5, 1e6, 1e7]
)");
  EXPECT_EQ(spec.points, 3 + 1 + 1);
  EXPECT_EQ(value_of(sweep_point(spec, 2), "controller.pj"), 100);
  EXPECT_EQ(value_of(sweep_point(spec, 2), "controller.Q"), 1e7);
  EXPECT_NE(refused_with(R"(
mode = "zip"
[[axis]]
key = "controller.pj"
values = [1, 10, 100]
[[axis]]
key = "controller.Q"
values = [1e5, 1e6]
)")
                .find("equal length"),
            std::string::npos);
}

TEST(SweepSpec, LatinHypercubeHasOneSampleInEveryStratumAndIsSeeded) {
  const std::string text = R"(
mode = "lhs"
samples = 50
seed = 7
[[axis]]
key = "controller.pj"
controller = "ENMPC"
range = [0.01, 100]
log = true
[[axis]]
key = "vdc"
range = [300, 500]
)";
  const SweepSpec a = parsed(text), b = parsed(text);
  EXPECT_EQ(a.points, 3 * 50);  // vdc applies to every controller
  std::set<int> strata_pj, strata_vdc;
  for (long id = 0; id < 50; ++id) {
    const SweepPoint p = sweep_point(a, id);
    EXPECT_EQ(value_of(p, "controller.pj"), value_of(sweep_point(b, id), "controller.pj"));
    const double u = (std::log10(value_of(p, "controller.pj")) + 2) / 4;
    strata_pj.insert(static_cast<int>(u * 50));
    strata_vdc.insert(static_cast<int>((p.scenario.vdc - 300) / 200 * 50));
  }
  EXPECT_EQ(strata_pj.size(), 50u);
  EXPECT_EQ(strata_vdc.size(), 50u);
  const SweepSpec c = parsed(std::string(text).replace(text.find("seed = 7"), 8, "seed = 8"));
  EXPECT_NE(sweep_point(a, 0).scenario.vdc, sweep_point(c, 0).scenario.vdc);
}

TEST(SweepSpec, MonteCarloPerturbsEveryPlantParameterWithinTheSpread) {
  const SweepSpec spec = parsed(R"(
[[axis]]
key = "controller.pj"
controller = "ENMPC"
values = [1, 10]
[montecarlo]
samples = 200
seed = 3
spread = 0.2
)");
  EXPECT_EQ(spec.points, 2 * 200 + 200 + 200);
  const enmpc::LimParameters<double> nominal;
  double lo = 2, hi = 0;
  long invalid = 0;
  for (long id = 0; id < 200; ++id) {
    const SweepPoint p = sweep_point(spec, id);
    ASSERT_EQ(p.factors.size(), 8u);
    for (double f : p.factors) {
      lo = std::min(lo, f);
      hi = std::max(hi, f);
    }
    EXPECT_DOUBLE_EQ(value_of(p, "plant.Rs"), nominal.Rs * p.factors[0]);
    // The controller keeps Table 2.
    EXPECT_EQ(enmpc_settings(p.scenario).params.model.Rs, nominal.Rs);
    invalid += !p.invalid.empty();
    // Common random numbers: design 1 and the other controllers meet the same plants.
    EXPECT_EQ(value_of(sweep_point(spec, 200 + id), "plant.Lm"), value_of(p, "plant.Lm"));
    EXPECT_EQ(value_of(sweep_point(spec, 400 + id), "plant.Lm"), value_of(p, "plant.Lm"));
  }
  EXPECT_GE(lo, 0.8);
  EXPECT_LT(hi, 1.2);
  EXPECT_LT(lo, 0.82);
  EXPECT_GT(hi, 1.18);
  // Lm up, Ls or Lr down by 20 % breaks sigma > 0 for some draws: recorded, not refused.
  EXPECT_GT(invalid, 0);
  EXPECT_EQ(check_points(spec), "");
}

TEST(SweepSpec, BadSpecsAreRefusedInOneLineNamingTheKey) {
  const std::string base = kBase;
  EXPECT_NE(refused_with("[[axis]]\nkey = \"controller.nope\"\nvalues = [1]\n").find("axis[0].key"),
            std::string::npos);
  EXPECT_NE(refused_with("[[axis]]\nkey = \"controller.pj\"\nvalues = []\n").find("values"),
            std::string::npos);
  EXPECT_NE(refused_with("[[axis]]\nkey = \"controller.pj\"\nvalues = [-1]\n").find("pj"),
            std::string::npos);
  EXPECT_NE(refused_with("[[axis]]\nkey = \"controller.nu\"\nvalues = [1.5]\n").find("nu"),
            std::string::npos);
  EXPECT_NE(refused_with("[[axis]]\nkey = \"controller.pj\"\ncontroller = \"X\"\nvalues = [1]\n")
                .find("no controller is labelled"),
            std::string::npos);
  EXPECT_NE(refused_with("[[axis]]\nkey = \"controller.period\"\ncontroller = \"ENMPC\"\n"
                         "values = [1e-4]\n")
                .find("not a key of controller"),
            std::string::npos);
  EXPECT_NE(refused_with("bogus = 1\n").find("bogus"), std::string::npos);
  EXPECT_NE(refused_with("mode = \"random\"\n").find("samples"), std::string::npos);
  EXPECT_NE(refused_with("[montecarlo]\nsamples = 10\nspread = 1.5\n").find("spread"),
            std::string::npos);
  EXPECT_NE(refused_with("[montecarlo]\nsamples = 10\nparameters = [\"Xs\"]\n").find("Xs"),
            std::string::npos);
  EXPECT_NE(refused("scenario = \"nope.toml\"\n").find("nope.toml"), std::string::npos);
  EXPECT_NE(
      refused("[base]\nduration = -1\n[[base.controller]]\ntype = \"enmpc\"\n").find("duration"),
      std::string::npos);
  // A grid too large is counted, not expanded.
  SweepSpec big;
  std::string error;
  ASSERT_TRUE(
      parse_sweep_spec("[[axis]]\nkey = \"vdc\"\nlinspace = [100, 500, 1000000]\n"
                       "[[axis]]\nkey = \"controller.pj\"\nlinspace = [0, 1, 3]\n" +
                           base,
                       "spec.toml", big, error, kMaxSweep))
      << error;
  EXPECT_GT(big.points, kLargeSweep);
}

TEST(SweepSpec, AnImpossiblePointIsRefusedBeforeAnythingRuns) {
  // Lm above sqrt(Ls Lr) makes the plant impossible.
  const SweepSpec spec = parsed("[[axis]]\nkey = \"plant.Lm\"\nvalues = [0.02, 0.03]\n");
  const std::string e = check_points(spec);
  EXPECT_NE(e.find("point 1"), std::string::npos) << e;
  EXPECT_NE(e.find("plant.Lm = 0.03"), std::string::npos) << e;
}

TEST(SweepRandom, IsTheSplitMix64Sequence) {
  // First outputs of SplitMix64 seeded with 0 (Vigna's reference splitmix64.c).
  SweepRandom r(0);
  EXPECT_EQ(r.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(r.next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(r.next(), 0x06c45d188009454fULL);
}

TEST(Pareto, FrontMatchesBruteForceDominanceOnRandomSets) {
  SweepRandom r(11);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(r.below(60));
    std::vector<MetricPoint> points(static_cast<std::size_t>(n));
    // Coarse values so that ties in x, in y and duplicates occur.
    for (MetricPoint& p : points)
      p = {static_cast<double>(r.below(12)), static_cast<double>(r.below(12))};
    std::vector<std::size_t> expected;
    for (int i = 0; i < n; ++i) {
      bool dominated = false;
      for (int j = 0; j < n; ++j)
        dominated = dominated || (points[j].x <= points[i].x && points[j].y <= points[i].y &&
                                  (points[j].x < points[i].x || points[j].y < points[i].y));
      if (!dominated) expected.push_back(static_cast<std::size_t>(i));
    }
    std::vector<std::size_t> front = pareto_front(points);
    std::sort(front.begin(), front.end());
    EXPECT_EQ(front, expected) << "trial " << trial;
  }
}

TEST(Pareto, PercentilesAndHistogram) {
  // numpy.percentile([1, 2, 3, 4, 10], [5, 50, 95]) = 1.2, 3, 8.8
  EXPECT_NEAR(percentile({10, 1, 3, 2, 4}, 0.05), 1.2, 1e-12);
  EXPECT_EQ(percentile({10, 1, 3, 2, 4}, 0.5), 3);
  EXPECT_NEAR(percentile({10, 1, 3, 2, 4}, 0.95), 8.8, 1e-12);
  const Histogram h = histogram({0, 1, 2, 3, 4, 4}, 4);
  EXPECT_EQ(h.counts, (std::vector<long>{1, 1, 1, 3}));
}

TEST(SweepStore, CsvIsRfc4180) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(results_csv({"id", "label"}, {{std::int64_t{1}, std::string("x,y")}}),
            "id,label\r\n1,\"x,y\"\r\n");
  // Doubles in their shortest exact form.
  EXPECT_EQ(cell_text(0.1), "0.1");
  EXPECT_EQ(std::stod(cell_text(1.0 / 3.0)), 1.0 / 3.0);
}

// OWASP's list of what a spreadsheet evaluates at the start of a cell; numbers stay numbers.
TEST(SweepStore, TextCellsASpreadsheetWouldRunStayText) {
  for (const std::string text : {"=1+1", "+1", "-2", "@SUM(A1)", "\tx"})
    EXPECT_EQ(csv_text(text), "'" + text) << text;
  EXPECT_EQ(csv_text("\rx"), "\"'\rx\"");
  EXPECT_EQ(csv_text("=a,b"), "\"'=a,b\"");
  EXPECT_EQ(csv_text("a=b"), "a=b");
  EXPECT_EQ(csv_text(""), "");
  EXPECT_EQ(cell_field(Cell{-1.5}), "-1.5");
  EXPECT_EQ(cell_field(Cell{std::int64_t{-3}}), "-3");
  EXPECT_EQ(cell_field(Cell{std::string("-1.5")}), "'-1.5");
  EXPECT_EQ(results_csv({"label"}, {{std::string("=cmd|' /C calc'!A0")}}),
            "label\r\n'=cmd|' /C calc'!A0\r\n");
}

TEST(SweepStore, NoControlCharacterSurvivesOneLineOrAMarkdownCell) {
  // ESC, BEL, DEL and the C1 control CSI (U+009B, C2 9B in UTF-8); the micro sign stays.
  const std::string hostile =
      "a\x1b[31mb\x07c\x7f\xc2\x9b"
      "d\xc2\xb5";
  for (const std::string& text : {one_line(hostile), markdown_cell(hostile)}) {
    EXPECT_EQ(text.find_first_of("\x1b\x07\x7f"), std::string::npos) << text;
    EXPECT_EQ(text.find("\xc2\x9b"), std::string::npos) << text;
    EXPECT_NE(text.find("\xc2\xb5"), std::string::npos) << text;
  }
}

// The checks of every open, on a store made by create(): what a sweep writes is read back;
// every departure from it is refused in one line.
TEST(SweepStore, IsTrustedOnlyAfterItsChecks) {
  const SweepSpec spec = parsed("[[axis]]\nkey = \"vdc\"\nvalues = [380, 400]\n");
  const SweepColumns columns = sweep_columns(spec);
  const std::string hash = sweep_hash(spec, columns);
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("enmpc_store_unit_" + std::to_string(::getpid()) + ".sqlite");
  std::filesystem::remove(path);
  ASSERT_EQ(SweepStore::create(path, columns, hash, spec.text, spec.points), "");
  EXPECT_NE(SweepStore::create(path, columns, hash, spec.text, spec.points), "");  // O_EXCL
  std::string error;
  {
    auto store = SweepStore::open_resume(path, columns, hash, spec.points, error);
    ASSERT_TRUE(store) << error;
    PointRecord row = run_point(spec, columns, 1, "", error);
    ASSERT_TRUE(store->insert(row, error)) << error;
    std::vector<long> final_ids, rerun;
    ASSERT_TRUE(store->stored_ids(final_ids, rerun, error));
    EXPECT_EQ(final_ids, std::vector<long>{1});
    EXPECT_TRUE(rerun.empty());
    EXPECT_FALSE(store->insert(row, error));  // a point stored twice is an error
    EXPECT_EQ(error.find('\n'), std::string::npos);
    store->finish();
  }
  // Another spec, another point count.
  EXPECT_FALSE(SweepStore::open_resume(path, columns, "0000000000000000", spec.points, error));
  EXPECT_NE(error.find("different spec"), std::string::npos) << error;
  EXPECT_FALSE(SweepStore::open_resume(path, columns, hash, spec.points + 1, error));
  // Read from the file and from its bytes alike.
  auto read = SweepStore::open_read(path, error);
  ASSERT_TRUE(read) << error;
  EXPECT_EQ(read->points(), spec.points);
  std::vector<std::vector<Cell>> rows;
  ASSERT_TRUE(read->rows(rows, error)) << error;
  ASSERT_EQ(rows.size(), 1u);
  read.reset();
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  auto copy = SweepStore::open_bytes(bytes, "copy", error);
  ASSERT_TRUE(copy) << error;
  std::vector<std::vector<Cell>> copied;
  ASSERT_TRUE(copy->rows(copied, error)) << error;
  EXPECT_EQ(copied, rows);
  // Not a database: refused before SQLite sees it.
  EXPECT_FALSE(SweepStore::open_bytes(std::string(4096, '\0'), "zeros", error));
  EXPECT_NE(error.find("not an SQLite file"), std::string::npos) << error;
  std::filesystem::remove(path);
}

TEST(SweepSpec, TheSizeIsCheckedBeforeAnySampleIsDrawn) {
  const std::string lhs =
      "mode = \"lhs\"\nsamples = 900000000\n[[axis]]\nkey = \"vdc\"\nrange = [300, 500]\n";
  // 2.7e9 points over three families: refused at once (drawn, they would take 21 GB).
  const std::string e = refused_with(lhs);
  EXPECT_NE(e.find("at most 1000000000"), std::string::npos) << e;
  SweepSpec spec;
  std::string error;
  EXPECT_FALSE(
      parse_sweep_spec("mode = \"lhs\"\nsamples = 2000000\n[[axis]]\nkey = "
                       "\"controller.pj\"\nrange = [1, 10]\n" +
                           std::string(kBase),
                       "spec.toml", spec, error));
  EXPECT_NE(error.find("pass --yes"), std::string::npos) << error;
}

TEST(SweepSpec, CheckPointsReportsItsProgress) {
  const SweepSpec spec =
      parsed("[[axis]]\nkey = \"vdc\"\nlinspace = [300, 500, 5000]\n[montecarlo]\nsamples = 3\n");
  long calls = 0, last_checked = -1, last_total = -1;
  EXPECT_EQ(check_points(spec,
                         [&](long checked, long total) {
                           ++calls;
                           last_checked = checked;
                           last_total = total;
                         }),
            "");
  // Each design's first Monte-Carlo sample only: 3 families x 5000 designs.
  EXPECT_EQ(last_total, 15000);
  EXPECT_EQ(last_checked, 15000);
  EXPECT_GE(calls, 4);
}

TEST(SweepRecord, CborRoundTripIsExact) {
  PointRecord r{7, {std::int64_t{7}, 1.0 / 3.0, std::string("ok"), std::monostate{}, -0.0}};
  PointRecord back;
  ASSERT_TRUE(decode_record(encode_record(r), back));
  EXPECT_EQ(back.id, 7);
  ASSERT_EQ(back.cells.size(), r.cells.size());
  EXPECT_EQ(std::get<std::int64_t>(back.cells[0]), 7);
  EXPECT_EQ(std::get<double>(back.cells[1]), 1.0 / 3.0);
  EXPECT_EQ(std::get<std::string>(back.cells[2]), "ok");
  EXPECT_TRUE(std::holds_alternative<std::monostate>(back.cells[3]));
}

TEST(SweepRecord, EveryNumericSummaryFieldIsAMetricColumn) {
  const SweepSpec spec = parsed("");
  const SweepColumns c = sweep_columns(spec);
  for (const char* metric : {"transitions_per_s", "rms_speed_error", "max_flux", "max_current",
                             "constraint_violations", "settling_time_load", "nodes_per_step"})
    EXPECT_GE(c.index_of(metric), 0) << metric;
  EXPECT_EQ(c.columns[c.index_of("controller_ns.p99")].role, ColumnRole::kTiming);
  EXPECT_EQ(c.columns[c.index_of("plant.Rs")].role, ColumnRole::kInput);
  EXPECT_GE(c.index_of("controller.force_band"), 0);  // DTC inputs too
}

}  // namespace
