#pragma once
// Runs gnuplot on a script with an argument vector (no shell), in a given folder, its
// messages into a log file. User text never reaches the script as code: scripts refer to
// data files by fixed names and take labels from those files.

#include <filesystem>
#include <string>

namespace enmpc::app {

struct GnuplotRun {
  bool found = false;  // gnuplot is installed
  bool ok = false;     // and exited 0
  std::string log;     // its messages
  // The line of the log that says why it failed ("pareto.gp" line 9: ...), else its last line.
  std::string error_line() const;
};

// The log is folder/gnuplot.log, created afresh (never through a link); it is removed when
// gnuplot succeeds.
GnuplotRun run_gnuplot(const std::filesystem::path& folder, const std::string& script_name);

}  // namespace enmpc::app
