#include "plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "sim/one_line.hpp"
#include "sim/writers.hpp"

extern char** environ;

namespace enmpc::app {
namespace {

namespace fs = std::filesystem;

// gnuplot's first message that says what went wrong, for the one-line error.
std::string first_error(const fs::path& log) {
  std::ifstream in(log);
  std::string line, first;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;
    if (first.empty()) first = line;
    if (line.find("error") != std::string::npos || line.find("rror:") != std::string::npos)
      return line;
  }
  return first.empty() ? "no message" : first;
}

}  // namespace

bool gnuplot_available() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && ::access((fs::path(dir) / "gnuplot").c_str(), X_OK) == 0) return true;
  return false;
}

PlotOutcome make_plots(const fs::path& set_dir, const std::string& title,
                       const std::vector<PlotRun>& runs, const PlotNotes& notes) {
  const fs::path figures = "figures";
  std::error_code error;
  fs::create_directories(set_dir / figures, error);
  if (error)
    return {false, sim::one_line(fmt::format("cannot create {}: {}", (set_dir / figures).string(),
                                             error.message()))};
  const auto fail = [&](const std::string& why) {
    std::error_code ignored;
    fs::remove_all(set_dir / figures, ignored);
    return PlotOutcome{false, sim::one_line(why)};
  };
  if (std::string e = sim::write_file_atomically(set_dir / figures / "plots.gp",
                                                 sim::plot_script(figures, title, runs, notes));
      !e.empty())
    return fail(e);

  const fs::path log = set_dir / figures / "gnuplot.log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addchdir_np(&actions, set_dir.c_str());
  std::string program = "gnuplot", script = (figures / "plots.gp").string();
  char* argv[] = {program.data(), script.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return fail(fmt::format("cannot start gnuplot: {}", std::strerror(spawned)));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return fail(fmt::format("gnuplot failed ({}): {}",
                            WIFEXITED(status) ? fmt::format("exit {}", WEXITSTATUS(status))
                                              : fmt::format("signal {}", WTERMSIG(status)),
                            first_error(log)));
  for (const std::string& file : sim::plot_files())
    if (fs::file_size(set_dir / figures / file, error) == 0 || error)
      return fail(fmt::format("gnuplot drew no {}: {}", file, first_error(log)));
  fs::remove(log, error);
  return {true, "figures (PNG and SVG) drawn"};
}

}  // namespace enmpc::app
