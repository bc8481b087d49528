// libFuzzer target (issue 8): arbitrary bytes as labels and a title through everything that
// writes user text for another language: the gnuplot script (its code must not change: user
// text only inside strings), CSV fields (read back as written, RFC 4180), Markdown cells (no
// line break, no unescaped pipe), folder names ([a-z0-9-], never empty) and one-line messages.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/one_line.hpp"
#include "sim/plot_script.hpp"
#include "sim/table_text.hpp"
#include "sim/writers.hpp"

#include "../tests/gnuplot_skeleton.hpp"
#include "../tests/rfc4180_reader.hpp"
#include "fuzz_check.hpp"

namespace {

// The input split at its first two NUL bytes: label a, label b, title.
std::vector<std::string> parts(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> out(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0 && out.size() < 3)
      out.emplace_back();
    else
      out.back() += static_cast<char>(data[i]);
  }
  out.resize(3);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace enmpc::sim;
  const std::vector<std::string> p = parts(data, size);
  const std::string &a = p[0], &b = p[1], &title = p[2];

  Scenario s;
  s.duration = 0.3;
  const std::string script =
      plot_script("figures", title, {{a, folder_name(a), s, 1, 1}, {b, folder_name(b), s, 3, 0}});
  const std::string plain = plot_script("figures", "T", {{"A", "a", s, 1, 1}, {"B", "b", s, 3, 0}});
  require(enmpc::test::gnuplot_skeleton(script) == enmpc::test::gnuplot_skeleton(plain));

  const std::string quoted = gnuplot_string(a);
  require(quoted.size() >= 2 && quoted.front() == '\'' && quoted.back() == '\'');
  require(quoted.find_first_of("\n\r") == std::string::npos);

  const auto rows = enmpc::test::read_csv(csv_field(a) + "," + csv_field(b) + ",x\n");
  require(rows.size() == 1 && rows[0].size() == 3 && rows[0][0] == a && rows[0][1] == b);
  // As text: the same field, but what a spreadsheet would run as a formula starts with '.
  const auto text = enmpc::test::read_csv(csv_text(a) + ",x\n");
  const bool formula = !a.empty() && std::string("=+-@\t\r").find(a[0]) != std::string::npos;
  require(text.size() == 1 && text[0].size() == 2 && text[0][0] == (formula ? "'" : "") + a);

  const std::string cell = markdown_cell(a);
  require(cell.find_first_of("\n\r") == std::string::npos);
  for (std::size_t i = 0; i < cell.size(); ++i)
    if (cell[i] == '|') {
      std::size_t slashes = 0;
      while (slashes < i && cell[i - 1 - slashes] == '\\') ++slashes;
      require(slashes % 2 == 1);
    }

  const std::string folder = folder_name(a);
  require(!folder.empty() &&
          folder.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") == std::string::npos);
  require(one_line(a).find_first_of("\n\r") == std::string::npos);
  // Nothing that moves a terminal's cursor: no C0, DEL or (UTF-8) C1 control.
  const std::string line = one_line(a);
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    require(c >= 0x20 && c != 0x7f && !is_c1_control(line, i));
  }
  return 0;
}
