#pragma once
// A folder of results that changes as one unit (docs/HARDENING.md, "Output sets"). Every file
// of a run is written into a staging folder beside it and the staging folder is swapped in
// with one rename (renameat2 RENAME_EXCHANGE): a reader, a killed run or a full disk leaves
// either the complete previous set or the complete new one, never a mix. An advisory lock
// (flock on a sibling lock file) keeps two runs from writing one folder at once.
//
//   parent/name                     the set (holds enmpc-manifest.json)
//   parent/.name.enmpc-lock         lock file (kept: removing it would race other runs)
//   parent/.name.enmpc-staging-P-N  the new set while it is written; removed if not committed
//   parent/.name.enmpc-old-P-N      the previous set between swap and deletion
//
// Leftovers of killed runs (staging and old folders) are removed by the next run that takes
// the lock.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "file_digest.hpp"
#include "result_folder.hpp"

namespace enmpc::sim {

class OutputSet {
 public:
  OutputSet() = default;
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  OutputSet(OutputSet&& other) noexcept;
  OutputSet& operator=(OutputSet&& other) noexcept;
  ~OutputSet();  // not committed: the staging folder is removed; the lock is released

  // Opens the set at `folder` for writing: refuses folders no set may be (resolve_set_folder:
  // /, the current folder, a folder inside another set), creates its parent, takes the lock
  // (refused, not waited for, when another run holds it), cleans leftovers, checks that an
  // existing folder holds an earlier set of `enmpc run` and nothing else (so no file of the
  // user's and no sweep is ever deleted), and creates the empty staging folder. `what` names
  // the folder in messages ("--out out/run"). Returns "" or one line with the OS reason.
  std::string open(const std::filesystem::path& folder, const std::string& what);

  const std::filesystem::path& folder() const { return folder_; }
  const std::filesystem::path& staging() const { return staging_; }
  const std::string& run_id() const { return run_id_; }

  // Files already hashed while they were written (relative to the staging folder).
  void add_digest(const std::string& relative, const FileDigest& digest) {
    digests_[relative] = digest;
  }

  // Writes the manifest, syncs every file and folder, swaps the staging folder in and deletes
  // the previous set. "" or why not (the previous set is then untouched).
  std::string commit();

 private:
  void release();
  std::filesystem::path folder_, staging_;
  std::string what_, run_id_;
  std::map<std::string, FileDigest> digests_;
  FolderLock lock_;
};

// Whether `folder` (existing) may be replaced by a set: empty, a set of `enmpc run` with a
// manifest, or the files of a run of enmpc from before manifests (not a sweep's folder). "" or
// one line naming the entry that is not.
std::string check_replaceable(const std::filesystem::path& folder, const std::string& what);

// Free bytes for an unprivileged writer on the file system holding `path`; -1 if unknown.
long double free_bytes(const std::filesystem::path& path);

}  // namespace enmpc::sim
