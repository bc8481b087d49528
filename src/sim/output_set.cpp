#include "output_set.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "one_line.hpp"

namespace enmpc::sim {
namespace {

namespace fs = std::filesystem;

std::string sibling_name(const std::string& name, const char* kind) {
  static std::atomic<unsigned> counter{0};
  return fmt::format(".{}.enmpc-{}-{}-{}", name, kind, ::getpid(), counter++);
}

// Syncs a file or folder to disk (the data before the rename that publishes it).
int sync_path(const fs::path& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_DIRECTORY : 0) | O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int result = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return result;
}

bool hash_file(const fs::path& path, FileDigest& digest) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  std::vector<char> block(1 << 20);
  Fnv1a64 hash;
  digest = {};
  for (;;) {
    const ssize_t n = ::read(fd, block.data(), block.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    hash.add(block.data(), static_cast<std::size_t>(n));
    digest.bytes += static_cast<std::uint64_t>(n);
  }
  ::close(fd);
  digest.fnv1a64 = hash.value();
  return true;
}

// Files enmpc wrote before sets had manifests (kept replaceable so that upgrading works).
bool legacy_file(const fs::path& path) {
  static const std::set<std::string> kExtensions = {".csv", ".json", ".md",  ".png",    ".mat",
                                                    ".svg", ".gp",   ".log", ".partial"};
  return kExtensions.count(path.extension().string()) > 0;
}

// The first entry under `dir` (up to `depth` folders down) that is not such a file, or "".
std::string foreign_entry(const fs::path& dir, int depth) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const fs::file_status status = entry.symlink_status(error);
    if (fs::is_directory(status) && depth > 0) {
      if (std::string inner = foreign_entry(entry.path(), depth - 1); !inner.empty()) return inner;
    } else if (!fs::is_regular_file(status) || !legacy_file(entry.path())) {
      return entry.path().string();
    }
  }
  return error ? dir.string() : "";
}

}  // namespace

std::string check_replaceable(const fs::path& folder, const std::string& what) {
  if (set_kind(folder) == "sweep")
    return one_line(fmt::format(
        "{}: {} is the folder of an enmpc sweep (results.sqlite): choose another folder", what,
        folder.string()));
  std::error_code error;
  std::vector<std::string> entries;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error))
    entries.push_back(entry.path().filename().string());
  if (error)
    return fmt::format("{}: cannot read the folder {}: {}", what, folder.string(), error.message());
  if (entries.empty()) return {};
  const auto refuse = [&](const std::string& entry) {
    return one_line(fmt::format(
        "{}: {} holds '{}', which is not part of an earlier enmpc result set: move it away or "
        "choose another folder (a new set replaces the folder whole)",
        what, folder.string(), entry));
  };
  if (fs::is_regular_file(folder / kManifestName, error)) {
    std::set<std::string> listed = {kManifestName};
    try {
      std::ifstream in(folder / kManifestName);
      const nlohmann::json manifest = nlohmann::json::parse(in);
      for (const auto& [file, digest] : manifest.at("files").items())
        listed.insert(fs::path(file).begin()->string());
    } catch (const std::exception&) {
      return refuse(kManifestName);
    }
    for (const std::string& entry : entries)
      if (!listed.count(entry)) return refuse(entry);
    return {};
  }
  // A set from before manifests: its result files and figures, nothing else.
  const bool results = fs::exists(folder / "summary.json", error) ||
                       fs::exists(folder / "comparison.md", error) ||
                       fs::exists(folder / "speed.png", error);
  if (!results) return refuse(entries.front());
  if (std::string entry = foreign_entry(folder, 2); !entry.empty())
    return refuse(fs::path(entry).lexically_relative(folder).string());
  return {};
}

long double free_bytes(const fs::path& path) {
  struct statvfs info {};
  if (::statvfs(path.c_str(), &info) != 0) return -1;
  return static_cast<long double>(info.f_bavail) * static_cast<long double>(info.f_frsize);
}

OutputSet::OutputSet(OutputSet&& other) noexcept {
  *this = std::move(other);
}

OutputSet& OutputSet::operator=(OutputSet&& other) noexcept {
  if (this != &other) {
    release();
    folder_ = std::move(other.folder_);
    staging_ = std::move(other.staging_);
    what_ = std::move(other.what_);
    run_id_ = std::move(other.run_id_);
    digests_ = std::move(other.digests_);
    lock_ = std::move(other.lock_);
    other.staging_.clear();
  }
  return *this;
}

OutputSet::~OutputSet() {
  release();
}

void OutputSet::release() {
  if (!staging_.empty()) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
    staging_.clear();
  }
  lock_.release();
}

std::string OutputSet::open(const fs::path& folder, const std::string& what) {
  release();
  what_ = what;
  fs::path path;
  if (std::string e = resolve_set_folder(folder, what, path); !e.empty()) return e;
  const std::string name = path.filename().string();
  const fs::path parent = path.parent_path();
  std::error_code error;
  if (std::string e = lock_.take(path, what); !e.empty()) return e;

  // Leftovers of killed runs. A run killed between the two renames of the fallback swap
  // left the folder missing and the previous set as "old": put it back first.
  std::vector<fs::path> staging_left, old_left;
  for (const fs::directory_entry& entry : fs::directory_iterator(parent, error)) {
    const std::string entry_name = entry.path().filename().string();
    if (is_fresh_folder_name(entry_name, fmt::format(".{}.enmpc-staging", name)))
      staging_left.push_back(entry.path());
    if (is_fresh_folder_name(entry_name, fmt::format(".{}.enmpc-old", name)))
      old_left.push_back(entry.path());
  }
  if (!fs::exists(path, error) && old_left.size() == 1) {
    fs::rename(old_left.front(), path, error);
    if (!error) old_left.clear();
  }
  for (const fs::path& p : staging_left) fs::remove_all(p, error);
  for (const fs::path& p : old_left) fs::remove_all(p, error);

  if (fs::exists(path, error)) {
    if (!fs::is_directory(path, error))
      return one_line(fmt::format("{}: {} exists and is not a folder", what, path.string()));
    if (::access(path.c_str(), W_OK | X_OK) != 0)
      return one_line(
          fmt::format("{}: cannot replace {}: {}", what, path.string(), os_reason(errno)));
    if (std::string e = check_replaceable(path, what); !e.empty()) return e;
  }
  fs::path staging;
  if (std::string e = make_fresh_folder(parent, fmt::format(".{}.enmpc-staging", name), staging);
      !e.empty())
    return one_line(fmt::format("{}: {}", what, e));
  folder_ = path;
  staging_ = staging;
  std::random_device random;
  run_id_ = fmt::format("{:x}-{:x}-{:08x}",
                        std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count(),
                        ::getpid(), random());
  return {};
}

std::string OutputSet::commit() {
  if (staging_.empty()) return fmt::format("{}: nothing to commit", what_);
  std::error_code error;
  // The manifest: every file of the set with its size and hash, under the run id.
  nlohmann::json files = nlohmann::json::object();
  std::vector<fs::path> folders = {staging_};
  for (auto it = fs::recursive_directory_iterator(staging_, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    const fs::path relative = it->path().lexically_relative(staging_);
    if (it->is_directory()) {
      folders.push_back(it->path());
      continue;
    }
    FileDigest digest;
    if (auto known = digests_.find(relative.string()); known != digests_.end()) {
      digest = known->second;
    } else if (!hash_file(it->path(), digest)) {
      return one_line(
          fmt::format("{}: cannot read back {}: {}", what_, it->path().string(), os_reason(errno)));
    }
    files[relative.string()] = {{"bytes", digest.bytes},
                                {"fnv1a64", fmt::format("{:016x}", digest.fnv1a64)}};
  }
  if (error)
    return one_line(
        fmt::format("{}: cannot list {}: {}", what_, staging_.string(), error.message()));
  const std::string manifest =
      nlohmann::json{
          {"format", "enmpc output set"}, {"version", 1}, {"run_id", run_id_}, {"files", files}}
          .dump(2) +
      "\n";
  {
    const fs::path path = staging_ / kManifestName;
    std::FILE* out = std::fopen(path.c_str(), "wb");
    if (!out || std::fwrite(manifest.data(), 1, manifest.size(), out) != manifest.size() ||
        std::fflush(out) != 0 || ::fsync(::fileno(out)) != 0) {
      const int e = errno;
      if (out) std::fclose(out);
      return one_line(fmt::format("{}: cannot write {}: {}", what_, path.string(), os_reason(e)));
    }
    if (std::fclose(out) != 0)
      return one_line(
          fmt::format("{}: cannot write {}: {}", what_, path.string(), os_reason(errno)));
  }
  for (auto it = folders.rbegin(); it != folders.rend(); ++it)
    if (int e = sync_path(*it, true); e != 0)
      return one_line(fmt::format("{}: cannot sync {}: {}", what_, it->string(), os_reason(e)));

  fs::path previous;  // where the previous set is after the swap
  if (!fs::exists(folder_, error)) {
    if (::rename(staging_.c_str(), folder_.c_str()) != 0)
      return one_line(fmt::format("{}: cannot rename {} to {}: {}", what_, staging_.string(),
                                  folder_.string(), os_reason(errno)));
  } else if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, folder_.c_str(), RENAME_EXCHANGE) ==
             0) {
    previous = staging_;
  } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {
    // File systems without the exchange: two renames; a run killed between them is repaired
    // by the next one (open()).
    const fs::path old = folder_.parent_path() / sibling_name(folder_.filename().string(), "old");
    if (::rename(folder_.c_str(), old.c_str()) != 0)
      return one_line(
          fmt::format("{}: cannot rename {}: {}", what_, folder_.string(), os_reason(errno)));
    if (::rename(staging_.c_str(), folder_.c_str()) != 0) {
      const int e = errno;
      ::rename(old.c_str(), folder_.c_str());
      return one_line(fmt::format("{}: cannot rename {} to {}: {}", what_, staging_.string(),
                                  folder_.string(), os_reason(e)));
    }
    previous = old;
  } else {
    return one_line(fmt::format("{}: cannot swap {} in for {}: {}", what_, staging_.string(),
                                folder_.string(), os_reason(errno)));
  }
  staging_.clear();
  sync_path(folder_.parent_path(), true);
  if (!previous.empty()) fs::remove_all(previous, error);
  return {};
}

}  // namespace enmpc::sim
