#include "result_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bounded_file.hpp"
#include "one_line.hpp"

namespace enmpc::sim {
namespace {

namespace fs = std::filesystem;

bool all_digits(std::string_view text) {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Whether `inner` is `outer` or lies below it (both absolute and normal).
bool holds(const fs::path& outer, const fs::path& inner) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end() && !o->empty(); ++o, ++i)
    if (i == inner.end() || *o != *i) return false;
  return true;
}

}  // namespace

std::string os_reason(int error) {
  return std::strerror(error);
}

std::string resolve_set_folder(const fs::path& folder, const std::string& what,
                               fs::path& resolved) {
  if (folder.empty()) return fmt::format("{} must name a folder", what);
  std::error_code error;
  fs::path path = fs::absolute(folder, error);
  if (error) return one_line(fmt::format("{}: {}: {}", what, folder.string(), error.message()));
  path = path.lexically_normal();
  if (!path.has_filename()) path = path.parent_path();  // "out/" -> "out"
  const std::string name = path.filename().string();
  if (name.empty() || name == "." || name == ".." || path == path.root_path())
    return one_line(fmt::format("{} must name a folder below /, not {}", what, folder.string()));
  struct stat info {};
  if (::lstat(path.c_str(), &info) == 0) {
    if (S_ISLNK(info.st_mode)) {
      path = fs::canonical(path, error);  // the set is the folder the link points to
      if (error)
        return one_line(fmt::format("{}: {} is a link that cannot be followed: {}", what,
                                    folder.string(), error.message()));
    }
  } else if (errno != ENOENT) {
    return one_line(fmt::format("{}: {}: {}", what, folder.string(), os_reason(errno)));
  }
  // With links in its parents resolved: the folder must not hold the current folder (a set
  // replaces its folder whole) nor lie inside another set.
  const fs::path real = fs::weakly_canonical(path, error);
  if (error) return one_line(fmt::format("{}: {}: {}", what, folder.string(), error.message()));
  const fs::path here = fs::current_path(error);
  if (!error && holds(real, here))
    return one_line(fmt::format(
        "{}: {} is the current folder or holds it: name a folder of its own for the results", what,
        folder.string()));
  for (fs::path up = real.parent_path(); up != up.root_path() && !up.empty();
       up = up.parent_path()) {
    struct stat manifest {};
    if (::lstat((up / kManifestName).c_str(), &manifest) == 0 && S_ISREG(manifest.st_mode))
      return one_line(fmt::format(
          "{}: {} is inside {}, the result set of an enmpc {}: choose a folder outside it", what,
          folder.string(), up.string(), set_kind(up) == "sweep" ? "sweep" : "run"));
  }
  resolved = path;
  return {};
}

std::string set_kind(const fs::path& folder) {
  const fs::path path = folder / kManifestName;
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) return errno == ENOENT ? "" : "unreadable";
  std::string text, error;
  if (!S_ISREG(info.st_mode) || !read_bounded_file(path, "manifest", 64 << 20, text, error))
    return "unreadable";
  const nlohmann::json manifest = nlohmann::json::parse(text, nullptr, false);
  if (!manifest.is_object()) return "unreadable";
  const auto kind = manifest.find("kind");
  if (kind == manifest.end()) return "run";
  return kind->is_string() ? kind->get<std::string>() : "unreadable";
}

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void FolderLock::release() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
  fd_ = -1;
}

std::string FolderLock::take(const fs::path& folder, const std::string& what) {
  release();
  const fs::path parent = folder.parent_path();
  std::error_code error;
  fs::create_directories(parent, error);
  if (error)
    return one_line(
        fmt::format("{}: cannot create the folder {}: {}", what, parent.string(), error.message()));
  const fs::path lock = parent / fmt::format(".{}.enmpc-lock", folder.filename().string());
  // Read-only is enough for flock: a lock file another user created locks for everyone.
  fd_ = ::open(lock.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0)
    return one_line(
        fmt::format("{}: cannot write in {}: {}", what, parent.string(), os_reason(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    release();
    if (e == EWOULDBLOCK)
      return one_line(fmt::format(
          "{}: {} is being written by another enmpc run (it holds {}): wait for it to finish "
          "or choose another folder",
          what, folder.string(), lock.string()));
    return one_line(fmt::format("{}: cannot lock {}: {}", what, lock.string(), os_reason(e)));
  }
  return {};
}

std::string make_fresh_folder(const fs::path& parent, const std::string& prefix, fs::path& made) {
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const fs::path path = parent / fmt::format("{}-{}-{}", prefix, ::getpid(), counter++);
    if (::mkdir(path.c_str(), 0755) == 0) {
      made = path;
      return {};
    }
    if (errno != EEXIST)
      return one_line(fmt::format("cannot write in {}: {}", parent.string(), os_reason(errno)));
  }
  return one_line(
      fmt::format("cannot write in {}: no free name for a staging folder", parent.string()));
}

bool is_fresh_folder_name(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() + 1 || name.compare(0, prefix.size(), prefix) != 0 ||
      name[prefix.size()] != '-')
    return false;
  const std::string rest = name.substr(prefix.size() + 1);
  const auto dash = rest.find('-');
  return dash != std::string::npos && all_digits(rest.substr(0, dash)) &&
         all_digits(rest.substr(dash + 1));
}

}  // namespace enmpc::sim
