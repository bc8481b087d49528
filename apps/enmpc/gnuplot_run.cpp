#include "gnuplot_run.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace enmpc::app {

std::string GnuplotRun::error_line() const {
  std::istringstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find("\" line ") != std::string::npos && line.find(':') != std::string::npos)
      return line;
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

GnuplotRun run_gnuplot(const std::filesystem::path& folder, const std::string& script_name) {
  GnuplotRun outcome;
  const std::string log = (folder / "gnuplot.log").string();
  const std::string dir = folder.string();
  const pid_t child = fork();
  if (child < 0) return outcome;
  if (child == 0) {
    unlink(log.c_str());
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    if (chdir(dir.c_str()) != 0) _exit(126);
    char* const argv[] = {const_cast<char*>("gnuplot"), const_cast<char*>(script_name.c_str()),
                          nullptr};
    execvp("gnuplot", argv);
    _exit(127);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
  }
  outcome.found = !(WIFEXITED(status) && WEXITSTATUS(status) == 127);
  outcome.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  outcome.log = text.str();
  std::error_code ignored;
  if (outcome.ok) std::filesystem::remove(folder / "gnuplot.log", ignored);
  return outcome;
}

}  // namespace enmpc::app
