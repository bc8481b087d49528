// User text as data: labels and titles through the gnuplot script, CSV and Markdown
// writers, and the output set's promises, at the unit level.

#include <gtest/gtest.h>

#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "gnuplot_skeleton.hpp"
#include "rfc4180_reader.hpp"
#include "sim/output_set.hpp"
#include "sim/plot_script.hpp"
#include "sim/table_text.hpp"

namespace enmpc::sim {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kHostile = {"x `touch /tmp/p` y",
                                           "T\nsystem 'touch /tmp/p'\n#",
                                           "a'b''c",
                                           "\"; system(\"id\") #",
                                           "@macro",
                                           "$(id)",
                                           "back\\slash\\",
                                           "tab\there\r\n",
                                           "pipe | and , comma",
                                           "é日本\x01\x7f",
                                           "'",
                                           "''",
                                           "\"",
                                           "\\",
                                           "\n",
                                           std::string("nul\0in", 6)};

std::string random_text(std::mt19937& random) {
  static const std::string alphabet = "a,\"'`|\\\n\r\t#@$;()*_[]<>!x ";
  std::uniform_int_distribution<std::size_t> length(0, 24), pick(0, alphabet.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255), coin(0, 9);
  std::string s(length(random), ' ');
  for (char& c : s) c = coin(random) ? alphabet[pick(random)] : static_cast<char>(byte(random));
  return s;
}

std::vector<PlotRun> runs_labelled(const std::string& a, const std::string& b) {
  Scenario s;
  s.duration = 1.0;
  return {{a, "folder-a", s, 1, 5000}, {b, "folder-b", s, 1, 5000}};
}

TEST(GnuplotText, UserTextNeverChangesTheScriptsCode) {
  const std::string benign =
      test::gnuplot_skeleton(plot_script("figures", "Title", runs_labelled("A", "B")));
  for (const std::string& text : kHostile) {
    EXPECT_EQ(test::gnuplot_skeleton(plot_script("figures", text, runs_labelled(text, "B"))),
              benign)
        << text;
    EXPECT_EQ(test::gnuplot_skeleton(plot_script("figures", "T", runs_labelled("A", text))), benign)
        << text;
  }
  std::mt19937 random(8);
  for (int i = 0; i < 2000; ++i) {
    const std::string a = random_text(random), b = random_text(random), t = random_text(random);
    ASSERT_EQ(test::gnuplot_skeleton(plot_script("figures", t, runs_labelled(a, b))), benign)
        << a << " / " << b << " / " << t;
  }
}

TEST(GnuplotText, AStringIsOneLineWithItsQuotesDoubled) {
  EXPECT_EQ(gnuplot_string("it's"), "'it''s'");
  EXPECT_EQ(gnuplot_string("a\nb`c`"), "'a b`c`'");
  EXPECT_EQ(gnuplot_string(""), "''");
}

TEST(GnuplotText, ZoomsFollowTheRun) {
  Scenario s;
  s.duration = 0.3;  // ends before the load step at 0.5 s
  const std::string script = plot_script("figures", "t", {{"A", "a", s, 1, 5000}});
  EXPECT_EQ(script.find("Zoom around the load step"), std::string::npos);
  EXPECT_NE(script.find("set xrange [0.25:0.3]"), std::string::npos) << script;
  s.duration = 1.0;
  const std::string full = plot_script("figures", "t", {{"A", "a", s, 1, 5000}});
  EXPECT_NE(full.find("Zoom around the load step"), std::string::npos);
  EXPECT_NE(full.find("set xrange [0.49:0.54]"), std::string::npos);
  // A run that never switched has no log scale (no positive rate to draw).
  EXPECT_EQ(plot_script("figures", "t", {{"A", "a", s, 1, 0}}).find("set logscale y"),
            std::string::npos);
}

TEST(TableText, CsvFieldsReadBackAsWrittenWhateverTheyHold) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  std::mt19937 random(9);
  for (int i = 0; i < 5000; ++i) {
    std::vector<std::string> fields = {random_text(random), random_text(random), "x"};
    std::string line;
    for (std::size_t j = 0; j < fields.size(); ++j) line += (j ? "," : "") + csv_field(fields[j]);
    const auto rows = test::read_csv(line + "\n");
    ASSERT_EQ(rows.size(), 1u) << line;
    ASSERT_EQ(rows[0], fields) << line;
  }
}

TEST(TableText, MarkdownCellsStayInTheirCellAndLine) {
  EXPECT_EQ(markdown_cell("a|b"), "a\\|b");
  EXPECT_EQ(markdown_cell("a\nb"), "a<br>b");
  std::mt19937 random(10);
  for (int i = 0; i < 5000; ++i) {
    const std::string cell = markdown_cell(random_text(random));
    ASSERT_EQ(cell.find_first_of("\r\n"), std::string::npos);
    for (std::size_t j = 0; j < cell.size(); ++j)
      if (cell[j] == '|') {
        // Escaped: preceded by an odd number of backslashes.
        std::size_t slashes = 0;
        while (slashes < j && cell[j - 1 - slashes] == '\\') ++slashes;
        ASSERT_EQ(slashes % 2, 1u) << cell;
      }
  }
}

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("enmpc_set_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

TEST(OutputSetUnit, CommitSwapsTheWholeFolderAndAnUncommittedSetLeavesNoTrace) {
  const fs::path dir = scratch("commit");
  {
    OutputSet set;
    ASSERT_EQ(set.open(dir / "out/", "--out"), "");  // a trailing slash names the same folder
    EXPECT_EQ(set.folder(), dir / "out");
    write(set.staging() / "a.csv", "1");
    ASSERT_EQ(set.commit(), "");
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "a.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / kManifestName));
  {
    OutputSet set;
    ASSERT_EQ(set.open(dir / "out", "--out"), "");
    write(set.staging() / "b.csv", "2");
    // Not committed: dropped with the object.
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "a.csv"));
  EXPECT_FALSE(fs::exists(dir / "out" / "b.csv"));
  {
    OutputSet set;
    ASSERT_EQ(set.open(dir / "out", "--out"), "");
    write(set.staging() / "b.csv", "2");
    ASSERT_EQ(set.commit(), "");
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "a.csv"));  // the earlier set is gone whole
  EXPECT_TRUE(fs::exists(dir / "out" / "b.csv"));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_TRUE(entry.path().filename() == "out" || entry.path().filename() == ".out.enmpc-lock")
        << entry.path();
  fs::remove_all(dir);
}

TEST(OutputSetUnit, ASecondWriterIsRefusedWhileTheFirstHoldsTheLock) {
  const fs::path dir = scratch("lock");
  OutputSet first, second;
  ASSERT_EQ(first.open(dir / "out", "--out x"), "");
  const std::string refused = second.open(dir / "out", "--out x");
  EXPECT_NE(refused.find("being written by another enmpc run"), std::string::npos) << refused;
  ASSERT_EQ(first.commit(), "");
  first = OutputSet();  // releases the lock
  EXPECT_EQ(second.open(dir / "out", "--out x"), "");
  fs::remove_all(dir);
}

// A run killed between the two renames of the fallback swap (file systems without
// RENAME_EXCHANGE) leaves the folder missing and the previous set as ".out.enmpc-old-P-N":
// the next run puts it back before anything else.
TEST(OutputSetUnit, TheNextRunRepairsAnInterruptedFallbackSwap) {
  const fs::path dir = scratch("repair");
  fs::create_directories(dir / ".out.enmpc-old-123-0");
  write(dir / ".out.enmpc-old-123-0" / "summary.json", "{}");
  fs::create_directories(dir / ".out.enmpc-staging-123-1");
  OutputSet set;
  ASSERT_EQ(set.open(dir / "out", "--out"), "");
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / ".out.enmpc-old-123-0"));
  EXPECT_FALSE(fs::exists(dir / ".out.enmpc-staging-123-1"));
  fs::remove_all(dir);
}

TEST(OutputSetUnit, OnlyEmptyFoldersAndEarlierSetsMayBeReplaced) {
  const fs::path dir = scratch("replace");
  fs::create_directories(dir / "legacy" / "enmpc");
  write(dir / "legacy" / "comparison.md", "");
  write(dir / "legacy" / "enmpc" / "trace.csv", "");
  EXPECT_EQ(check_replaceable(dir / "legacy", "--out"), "");
  write(dir / "legacy" / "enmpc" / "notes.txt", "");
  EXPECT_NE(check_replaceable(dir / "legacy", "--out").find("notes.txt"), std::string::npos);
  fs::create_directories(dir / "data");
  write(dir / "data" / "measured.csv", "");  // CSV files, but no enmpc result
  EXPECT_NE(check_replaceable(dir / "data", "--out"), "");
  OutputSet set;
  EXPECT_NE(set.open(dir / "data", "--out"), "");
  EXPECT_TRUE(fs::exists(dir / "data" / "measured.csv"));
  EXPECT_NE(set.open("/", "--out"), "");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace enmpc::sim
