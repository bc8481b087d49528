#pragma once
// Runs the enmpc executable in tests without a shell: fork + execv with an argument vector,
// stdout and stderr captured, optional environment, resource limit and kill. The executable
// is ENMPC_EXECUTABLE, or $ENMPC_TEST_EXECUTABLE when set (to run these tests against another
// build, e.g. the one before a fix).

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace enmpc::test {

inline std::string executable() {
  const char* other = std::getenv("ENMPC_TEST_EXECUTABLE");
  return other && *other ? other : ENMPC_EXECUTABLE;
}

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Finished {
  int exit_code = -1;  // -1 if killed by a signal
  int signal = 0;
  std::string out, err;
  long max_rss_kb = 0;  // peak resident set size of the child [kB]
  int lines() const {
    int n = 0;
    for (char c : err) n += c == '\n';
    return n;
  }
};

class Child {
 public:
  // Starts `enmpc args...`; `in_child` runs between fork and exec (limits, signals).
  Child(const std::vector<std::string>& args, const std::filesystem::path& log_stem,
        const std::vector<std::string>& env = {}, const std::function<void()>& in_child = {})
      : out_(log_stem.string() + ".out"), err_(log_stem.string() + ".err") {
    std::vector<std::string> argv = {executable()};
    argv.insert(argv.end(), args.begin(), args.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      const int out = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out, 1);
      ::dup2(err, 2);
      for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
      if (in_child) in_child();
      std::vector<char*> raw;
      for (std::string& a : argv) raw.push_back(a.data());
      raw.push_back(nullptr);
      ::execv(raw[0], raw.data());
      ::_exit(127);
    }
  }
  pid_t pid() const { return pid_; }
  void kill(int signal = SIGKILL) { ::kill(pid_, signal); }
  // Waits at most `seconds`; kills the child (SIGKILL) if it has not ended by then.
  Finished wait_for(double seconds, bool* timed_out) {
    *timed_out = false;
    for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
      siginfo_t info{};
      if (::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
          info.si_pid == pid_)
        return wait();
      ::usleep(10000);
    }
    *timed_out = true;
    kill(SIGKILL);
    return wait();
  }
  Finished wait() {
    Finished f;
    int status = 0;
    rusage usage{};
    while (::wait4(pid_, &status, 0, &usage) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status)) f.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) f.signal = WTERMSIG(status);
    f.max_rss_kb = usage.ru_maxrss;
    f.out = slurp(out_);
    f.err = slurp(err_);
    return f;
  }

 private:
  pid_t pid_ = -1;
  std::filesystem::path out_, err_;
};

inline Finished run_enmpc(const std::vector<std::string>& args,
                          const std::filesystem::path& log_stem,
                          const std::vector<std::string>& env = {},
                          const std::function<void()>& in_child = {}) {
  return Child(args, log_stem, env, in_child).wait();
}

}  // namespace enmpc::test
