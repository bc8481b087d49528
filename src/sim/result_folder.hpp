#pragma once
// What every result set (`enmpc run`'s output set, `enmpc sweep`'s folder) shares: which folder
// it may be, its lock, and fresh staging folders (docs/HARDENING.md, "Output sets" and "Sweep
// folders").

#include <filesystem>
#include <string>

namespace enmpc::sim {

// The manifest at the root of every set. `enmpc run`'s lists every file with its size and hash;
// a sweep folder's says "kind": "sweep" (its files grow while it runs).
inline constexpr const char* kManifestName = "enmpc-manifest.json";

// Resolves the folder of a set given as `folder` (`what` names it in messages, "--out x") to
// an absolute path. Refused with one line: "", "/", a name that resolves to the current folder
// or one holding it (a set replaces its folder), and a folder inside another set. A link given
// as `folder` itself is followed (the set is where it points); "" or the message.
std::string resolve_set_folder(const std::filesystem::path& folder, const std::string& what,
                               std::filesystem::path& resolved);

// The kind a folder's manifest gives: "run" (manifests without a kind are `enmpc run`'s),
// "sweep", "" if there is no manifest, "unreadable" if it cannot be parsed.
std::string set_kind(const std::filesystem::path& folder);

// flock(LOCK_EX | LOCK_NB) on parent/.NAME.enmpc-lock beside the set's folder: one writer at a
// time, refused (never waited for) when another enmpc process holds it. The file is kept
// (deleting it would race another run).
class FolderLock {
 public:
  FolderLock() = default;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  FolderLock(FolderLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  FolderLock& operator=(FolderLock&& other) noexcept;
  ~FolderLock() { release(); }

  // Creates the parent folder if needed and takes the lock of `folder` (absolute). "" or one
  // line with the OS reason.
  std::string take(const std::filesystem::path& folder, const std::string& what);
  void release();

 private:
  int fd_ = -1;
};

// Creates a new, empty folder parent/PREFIX-PID-N (N counted up until the name is free, so two
// processes never share one, even with equal PIDs on two machines). "" or one line.
std::string make_fresh_folder(const std::filesystem::path& parent, const std::string& prefix,
                              std::filesystem::path& made);

// Whether `name` is PREFIX-PID-N as make_fresh_folder names them.
bool is_fresh_folder_name(const std::string& name, const std::string& prefix);

// The OS reason of an errno value.
std::string os_reason(int error);

}  // namespace enmpc::sim
