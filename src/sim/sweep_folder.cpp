#include "sweep_folder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <set>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "one_line.hpp"
#include "program_version.hpp"
#include "sweep_store.hpp"
#include "writers.hpp"

namespace enmpc::sim {
namespace {

namespace fs = std::filesystem;

bool all_digits(std::string_view text) {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool all_of_set(std::string_view text, std::string_view allowed) {
  return !text.empty() && text.find_first_not_of(allowed) == std::string_view::npos;
}

// "PREFIX<digits>SUFFIX"
bool numbered(std::string_view name, std::string_view prefix, std::string_view suffix) {
  return name.size() > prefix.size() + suffix.size() && name.starts_with(prefix) &&
         name.ends_with(suffix) &&
         all_digits(name.substr(prefix.size(), name.size() - prefix.size() - suffix.size()));
}

// Files at the top of a sweep folder: the store, its export and what pareto writes.
bool sweep_file(const std::string& name) {
  static const std::set<std::string> kNames = {kManifestName,
                                               "results.sqlite",
                                               "results.sqlite-wal",
                                               "results.sqlite-shm",
                                               "results.sqlite-journal",
                                               "results.csv",
                                               "pareto.csv",
                                               "pareto.png",
                                               "pareto.svg",
                                               "pareto.gp",
                                               "pareto_all.dat",
                                               "pareto_op.dat",
                                               "gnuplot.log",
                                               "montecarlo.csv",
                                               "montecarlo.md",
                                               "montecarlo.png",
                                               "montecarlo.svg",
                                               "montecarlo.gp"};
  if (kNames.count(name) || numbered(name, "pareto_front_", ".dat")) return true;
  // mc_<metric>_<n>.dat
  if (!name.starts_with("mc_") || !name.ends_with(".dat")) return false;
  const std::string middle = name.substr(3, name.size() - 7);
  const auto last = middle.rfind('_');
  return last != std::string::npos &&
         all_of_set(middle.substr(0, last), "abcdefghijklmnopqrstuvwxyz_") &&
         all_digits(middle.substr(last + 1));
}

// A temporary file of write_file_atomically (.NAME.PID-N.partial), left by a killed process.
bool temporary_file(const std::string& name) {
  return name.size() > 9 && name[0] == '.' && name.ends_with(".partial");
}

// A point's staging folder: .ID.enmpc-staging-PID-N.
bool point_staging(const std::string& name) {
  const auto at = name.find(".enmpc-staging");
  return name.size() > 1 && name[0] == '.' && at != std::string::npos && at > 1 &&
         all_digits(name.substr(1, at - 1)) && is_fresh_folder_name(name, name.substr(0, at + 14));
}

const std::set<std::string>& point_files() {
  static const std::set<std::string> kFiles = {"trace.csv", "switching.csv", "summary.json"};
  return kFiles;
}

struct Entry {
  std::string name;
  fs::file_type type;
};

// The entries of `dir` with their own type (links not followed); false if it cannot be read.
bool entries_of(const fs::path& dir, std::vector<Entry>& out) {
  std::error_code error;
  out.clear();
  fs::directory_iterator it(dir, error);
  for (; !error && it != fs::directory_iterator(); it.increment(error))
    out.push_back({it->path().filename().string(), it->symlink_status(error).type()});
  return !error;
}

// The first entry of a point's folder that is not a point's file, or "".
std::string foreign_in_point(const fs::path& dir, const std::string& relative) {
  std::vector<Entry> entries;
  if (!entries_of(dir, entries)) return relative;
  for (const Entry& e : entries) {
    const bool ours =
        (point_files().count(e.name) || temporary_file(e.name)) && e.type == fs::file_type::regular;
    if (!ours) return relative + "/" + e.name;
  }
  return {};
}

std::string manifest_text() {
  return nlohmann::json{{"format", "enmpc output set"},
                        {"version", 1},
                        {"kind", "sweep"},
                        {"store", "results.sqlite"},
                        {"created_by", program_version()}}
             .dump(2) +
         "\n";
}

}  // namespace

std::string foreign_entry(const fs::path& folder) {
  std::vector<Entry> entries;
  if (!entries_of(folder, entries)) return ".";
  for (const Entry& e : entries) {
    if (e.type == fs::file_type::regular && (sweep_file(e.name) || temporary_file(e.name)))
      continue;
    if (e.type == fs::file_type::directory && is_fresh_folder_name(e.name, ".pareto-staging"))
      continue;
    if (e.type != fs::file_type::directory || e.name != "points") return e.name;
    std::vector<Entry> points;
    if (!entries_of(folder / "points", points)) return "points";
    for (const Entry& p : points) {
      if (p.type == fs::file_type::directory && point_staging(p.name)) continue;
      if (p.type != fs::file_type::directory || !all_digits(p.name)) return "points/" + p.name;
      if (std::string inner = foreign_in_point(folder / "points" / p.name, "points/" + p.name);
          !inner.empty())
        return inner;
    }
  }
  return {};
}

std::string SweepFolder::open(const fs::path& folder, const std::string& what, Use use) {
  lock_.release();
  what_ = what;
  has_store_ = false;
  if (std::string e = resolve_set_folder(folder, what, path_); !e.empty()) return e;
  struct stat info {};
  const auto stat_error = [&] {
    return one_line(fmt::format("{}: {}: {}", what, path_.string(), os_reason(errno)));
  };
  if (use == Use::kRead && ::lstat(path_.c_str(), &info) != 0)
    return errno == ENOENT ? one_line(fmt::format("{}: {}: no such folder (run enmpc sweep first)",
                                                  what, path_.string()))
                           : stat_error();
  if (std::string e = lock_.take(path_, what); !e.empty()) return e;

  // What a sweep killed while it created the folder left beside it.
  std::vector<Entry> siblings;
  if (entries_of(path_.parent_path(), siblings))
    for (const Entry& e : siblings)
      if (is_fresh_folder_name(e.name, staging_prefix())) {
        std::error_code ignored;
        fs::remove_all(path_.parent_path() / e.name, ignored);
      }

  if (::lstat(path_.c_str(), &info) != 0) {
    if (errno != ENOENT) return stat_error();
    if (use == Use::kRead)
      return one_line(
          fmt::format("{}: {}: no such folder (run enmpc sweep first)", what, path_.string()));
    return {};
  }
  if (!S_ISDIR(info.st_mode))
    return one_line(fmt::format("{}: {} exists and is not a folder", what, path_.string()));
  const auto refuse_entry = [&](const std::string& entry) {
    return one_line(fmt::format(
        "{}: {} holds '{}', which is not part of an enmpc sweep (a sweep never overwrites, "
        "deletes or follows what it did not write): move it away or choose another folder",
        what, path_.string(), entry));
  };
  const std::string kind = set_kind(path_);
  struct stat store_info {};
  const bool store_there = ::lstat(store().c_str(), &store_info) == 0;
  if (kind.empty()) {
    std::vector<Entry> entries;
    if (!entries_of(path_, entries)) return stat_error();
    if (entries.empty()) {
      if (use == Use::kRead)
        return one_line(
            fmt::format("{}: {} holds no sweep (no results.sqlite)", what, path_.string()));
      return {};
    }
    // A sweep from before sweep folders had manifests: its store says which enmpc made it.
    if (!store_there) return refuse_entry(entries.front().name);
  } else if (kind == "run") {
    return one_line(fmt::format(
        "{}: {} is the result set of an enmpc run, not a sweep's folder: choose another folder",
        what, path_.string()));
  } else if (kind != "sweep") {
    return refuse_entry(kManifestName);
  } else if (use != Use::kRead) {
    if (std::string entry = foreign_entry(path_); !entry.empty()) return refuse_entry(entry);
    remove_leftovers();
  }
  if (!store_there)
    return one_line(
        fmt::format("{}: {} is a sweep's folder without its results.sqlite: choose another folder",
                    what, path_.string()));
  has_store_ = true;
  if (use == Use::kNew)
    return one_line(
        fmt::format("{} exists: pass --resume to finish that sweep, or choose another --out",
                    store().string()));
  return {};
}

std::string SweepFolder::staging_prefix() const {
  return fmt::format(".{}.enmpc-staging", path_.filename().string());
}

void SweepFolder::remove_leftovers() const {
  std::error_code ignored;
  std::vector<Entry> entries;
  if (entries_of(path_, entries))
    for (const Entry& e : entries) {
      if (e.type == fs::file_type::regular && temporary_file(e.name))
        ::unlink((path_ / e.name).c_str());
      if (e.type == fs::file_type::directory && is_fresh_folder_name(e.name, ".pareto-staging"))
        fs::remove_all(path_ / e.name, ignored);
    }
  std::vector<Entry> points;
  if (entries_of(path_ / "points", points))
    for (const Entry& p : points)
      if (p.type == fs::file_type::directory && point_staging(p.name))
        fs::remove_all(path_ / "points" / p.name, ignored);
}

std::string SweepFolder::create(const SweepColumns& columns, const std::string& hash,
                                const std::string& spec_text, long points) {
  fs::path staging;
  if (std::string e = make_fresh_folder(path_.parent_path(), staging_prefix(), staging); !e.empty())
    return one_line(fmt::format("{}: {}", what_, e));
  const auto fail = [&](const std::string& why) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    return one_line(fmt::format("{}: {}", what_, why));
  };
  if (std::string e =
          SweepStore::create(staging / "results.sqlite", columns, hash, spec_text, points);
      !e.empty())
    return fail(e);
  if (std::string e = write_file_atomically(staging / kManifestName, manifest_text()); !e.empty())
    return fail(e);
  // The folder appears whole: its manifest and its store (an empty folder is replaced).
  if (::rename(staging.c_str(), path_.c_str()) != 0)
    return fail(fmt::format("cannot rename {} to {}: {}", staging.string(), path_.string(),
                            os_reason(errno)));
  has_store_ = true;
  return {};
}

std::string SweepFolder::make_points_folder() const {
  const fs::path points = path_ / "points";
  if (::mkdir(points.c_str(), 0755) == 0) return {};
  struct stat info {};
  if (errno == EEXIST && ::lstat(points.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) return {};
  return one_line(fmt::format("{}: cannot create {}: {}", what_, points.string(),
                              errno == EEXIST ? "it is not a folder" : os_reason(errno)));
}

std::string stage_point(const fs::path& points_dir, long id, fs::path& staging) {
  return make_fresh_folder(points_dir, fmt::format(".{}.enmpc-staging", id), staging);
}

std::string publish_point(const fs::path& staging, const fs::path& points_dir, long id) {
  const fs::path target = points_dir / std::to_string(id);
  std::error_code ignored;
  if (::rename(staging.c_str(), target.c_str()) == 0) return {};
  if (errno == ENOTEMPTY || errno == EEXIST) {
    // An earlier run of this point, killed before its row was stored: replaced if it holds
    // nothing but a point's files.
    struct stat info {};
    const bool folder = ::lstat(target.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
    if (folder && foreign_in_point(target, target.filename().string()).empty()) {
      fs::remove_all(target, ignored);
      if (::rename(staging.c_str(), target.c_str()) == 0) return {};
    } else {
      fs::remove_all(staging, ignored);
      return one_line(
          fmt::format("{} holds files enmpc did not write: left as it is", target.string()));
    }
  }
  const int e = errno;
  fs::remove_all(staging, ignored);
  return one_line(
      fmt::format("cannot rename {} to {}: {}", staging.string(), target.string(), os_reason(e)));
}

}  // namespace enmpc::sim
