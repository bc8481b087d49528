// The code blocks of the docs are run: every ```toml block of docs/*.md and studies/**/*.md is a
// sweep spec (it has [[axis]] or [base]) or a scenario file, and must be accepted as it stands,
// copied verbatim; every repository path a ```sh block names must exist, and the sweep specs
// and scenario files its `enmpc` lines name must be accepted too. Nothing is simulated: the
// specs are parsed, expanded and every point checked with the rules of `enmpc run`.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "sim/scenario_file.hpp"
#include "sim/sweep_spec.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = ENMPC_SOURCE_DIR;

struct Block {
  fs::path page;
  int line = 0;  // of the opening fence
  std::string language, text;
};

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The Markdown pages whose blocks are checked: docs/ and studies/, sorted.
std::vector<fs::path> pages() {
  std::vector<fs::path> found;
  for (const char* folder : {"docs", "studies"})
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / folder))
      if (entry.is_regular_file() && entry.path().extension() == ".md" &&
          entry.path().filename() != "README.template.md")
        found.push_back(entry.path());
  std::sort(found.begin(), found.end());
  return found;
}

// An indented code line that is a command of the project (the studies quote commands so).
bool is_indented_command(const std::string& line) {
  if (line.rfind("    ", 0) != 0) return false;
  const std::string text = line.substr(line.find_first_not_of(' '));
  for (const char* start : {"enmpc ", "bash ", "/usr/bin/python3 ", "./build/"})
    if (text.rfind(start, 0) == 0) return true;
  return false;
}

// The fenced blocks of `language` in every page; "sh" also takes the indented command lines.
std::vector<Block> blocks(const std::string& language) {
  std::vector<Block> found;
  for (const fs::path& page : pages()) {
    std::istringstream in(read(page));
    std::string line;
    int number = 0;
    Block* open = nullptr;
    while (std::getline(in, line)) {
      ++number;
      if (!open && line.rfind("```", 0) == 0 && line.size() > 3) {
        found.push_back({page, number, line.substr(3), {}});
        open = &found.back();
      } else if (open && line.rfind("```", 0) == 0) {
        open = nullptr;
      } else if (open) {
        open->text += line + "\n";
      } else if (is_indented_command(line)) {
        found.push_back({page, number, "sh", line.substr(4) + "\n"});
      }
    }
  }
  std::erase_if(found, [&](const Block& b) { return b.language != language; });
  return found;
}

std::string where(const Block& b) {
  return fs::relative(b.page, kRoot).string() + ":" + std::to_string(b.line);
}

bool is_sweep_spec(const std::string& text) {
  return std::regex_search(
      text, std::regex(R"(^\s*\[\[axis\]\]|^\s*\[base\]|^\s*scenario\s*=)", std::regex::multiline));
}

// "" when the file is accepted (a sweep spec: parsed, expanded and every point checked).
std::string check_file_text(const std::string& text, const std::string& source) {
  std::string error;
  if (is_sweep_spec(text)) {
    enmpc::sim::SweepSpec spec;
    if (!enmpc::sim::parse_sweep_spec(text, source, spec, error)) return error;
    return enmpc::sim::check_points(spec);
  }
  enmpc::sim::ScenarioFile file;
  return enmpc::sim::parse_scenario(text, source, file, error) ? "" : error;
}

std::string check_file(const fs::path& path) {
  std::string error;
  if (is_sweep_spec(read(path))) {
    enmpc::sim::SweepSpec spec;
    if (!enmpc::sim::load_sweep_spec(path, spec, error)) return error;
    return enmpc::sim::check_points(spec);
  }
  enmpc::sim::ScenarioFile file;
  return enmpc::sim::load_scenario_file(path, file, error) ? "" : error;
}

}  // namespace

TEST(DocExamples, FindsTheBlocks) {
  // The two spec blocks of the reference pages at least, and the commands of the studies.
  EXPECT_GE(blocks("toml").size(), 2u);
  EXPECT_GE(blocks("sh").size(), 5u);
}

TEST(DocExamples, EveryTomlBlockIsAccepted) {
  for (const Block& b : blocks("toml")) {
    // A spec's relative paths are relative to its page's folder, as if saved beside it.
    const std::string source =
        (b.page.parent_path() / ("block-" + std::to_string(b.line) + ".toml")).string();
    EXPECT_EQ(check_file_text(b.text, source), "") << where(b) << " is refused, copied verbatim";
  }
}

TEST(DocExamples, EveryShBlockNamesFilesThatExistAndSpecsThatAreAccepted) {
  // A repository path: a word beginning with one of the tracked folders and holding a dot
  // (a file, not an output folder such as out/run).
  const std::regex path(
      R"((?:^|[\s=])((?:docs|studies|scenarios|tools|bench|examples|python|tests)/[A-Za-z0-9_./-]*\.[A-Za-z0-9]+))");
  const std::regex enmpc_file(
      R"(\benmpc\s+(?:sweep|run)\s+((?:studies|scenarios|bench)/\S+\.toml))");
  for (const Block& b : blocks("sh")) {
    std::istringstream in(b.text);
    std::string line;
    while (std::getline(in, line)) {
      const std::string command = line.substr(0, line.find('#'));
      for (std::sregex_iterator m(command.begin(), command.end(), path), end; m != end; ++m) {
        const std::string named = (*m)[1];
        if (named.find("out/") != std::string::npos) continue;
        EXPECT_TRUE(fs::exists(kRoot / named)) << where(b) << ": " << named << " does not exist";
      }
      std::smatch m;
      if (std::regex_search(command, m, enmpc_file) && fs::exists(kRoot / m[1].str())) {
        EXPECT_EQ(check_file(kRoot / m[1].str()), "") << where(b) << ": " << m[1] << " is refused";
      }
    }
  }
}

TEST(DocExamples, EveryKeyTableOfScenariosHasItsOwnHeadingAndHeader) {
  // docs/scenarios.md's generated part: each plug-in's rows form a table of their own, under a
  // "### " heading and a header row, so no machine's rows render under another table's header.
  std::istringstream in(read(kRoot / "docs" / "scenarios.md"));
  std::string line, previous_text;
  std::vector<std::string> table;
  int tables = 0;
  const auto close = [&] {
    if (table.empty()) return;
    ++tables;
    EXPECT_EQ(previous_text.rfind("### ", 0), 0u) << "a table under: " << previous_text;
    ASSERT_GE(table.size(), 3u) << "a table without rows under: " << previous_text;
    EXPECT_EQ(table[0].rfind("| key |", 0), 0u) << table[0];
    EXPECT_EQ(table[1].rfind("|---", 0), 0u) << table[1];
    for (std::size_t i = 2; i < table.size(); ++i)
      EXPECT_EQ(table[i].rfind("| `", 0), 0u) << "not a key row: " << table[i];
    table.clear();
  };
  bool generated = false;
  while (std::getline(in, line)) {
    if (line.rfind("<!-- generated by `enmpc settings --markdown`", 0) == 0) generated = true;
    if (!generated) continue;
    if (line.rfind("<!-- end of generated part", 0) == 0) break;
    if (line.rfind("|", 0) == 0) {
      table.push_back(line);
      continue;
    }
    close();
    if (!line.empty()) previous_text = line;
  }
  close();
  EXPECT_GE(tables, 10);  // the run, four machines, two converters, four controllers
}
