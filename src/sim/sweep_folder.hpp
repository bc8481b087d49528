#pragma once
// The folder of a sweep, a result set that grows as points finish (docs/SWEEPS.md, "The
// folder"; docs/HARDENING.md, "Sweep folders"):
//
//   DIR/enmpc-manifest.json  {"kind": "sweep"}: tells it from `enmpc run`'s sets and user folders
//   DIR/results.sqlite       the store (sweep_store.hpp), DIR/results.csv its export
//   DIR/points/<id>/         trace.csv, switching.csv, summary.json of the traced points
//   DIR/pareto.*, montecarlo.*, pareto_*.dat, mc_*.dat, gnuplot.log   what `enmpc pareto` writes
//
// One enmpc process at a time holds it (FolderLock: a second sweep, a --resume, an export or a
// pareto beside a running sweep is refused). It is created staged: the manifest and the empty
// store are written into a fresh sibling folder that is then renamed into place, so a folder
// that exists always holds both. A sweep never overwrites, deletes or follows what it did not
// write: a folder holding anything else, or a link, is refused; each point's files are written
// into a fresh folder and renamed into points/.

#include <filesystem>
#include <string>

#include "result_folder.hpp"
#include "sweep_record.hpp"

namespace enmpc::sim {

class SweepFolder {
 public:
  enum class Use {
    kNew,     // a new sweep: the folder must not hold one
    kResume,  // --resume: the folder may hold this sweep's store (or nothing yet)
    kRead,    // --export and pareto: the folder must hold a sweep
  };

  // Resolves and locks the folder and checks what it holds. `what` names it in messages
  // ("--out out/x"). "" or one line (the OS reason where there is one).
  std::string open(const std::filesystem::path& folder, const std::string& what, Use use);
  // Whether it holds a store (else create() makes the folder).
  bool has_store() const { return has_store_; }
  // Creates the folder, staged, with the manifest and an empty store. "" or one line.
  std::string create(const SweepColumns& columns, const std::string& hash,
                     const std::string& spec_text, long points);
  // Creates DIR/points if it is not there (for traces). "" or one line.
  std::string make_points_folder() const;
  // Removes what killed enmpc processes left in the folder (staging folders and temporary
  // files of ours, by name); the caller holds the folder.
  void remove_leftovers() const;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path store() const { return path_ / "results.sqlite"; }

 private:
  // .NAME.enmpc-staging, beside the folder (as an output set's).
  std::string staging_prefix() const;
  std::filesystem::path path_;
  std::string what_;
  FolderLock lock_;
  bool has_store_ = false;
};

// The first entry of a sweep folder that a sweep or pareto did not write, relative to it (a
// link anywhere counts), or "".
std::string foreign_entry(const std::filesystem::path& folder);

// A point's files are written into a fresh folder points_dir/.ID.enmpc-staging-PID-N
// (stage_point) and renamed to points_dir/ID (publish_point), replacing an earlier run's
// folder of that point only if it holds nothing but a point's files. "" or one line; a
// failed publish removes the staging folder.
std::string stage_point(const std::filesystem::path& points_dir, long id,
                        std::filesystem::path& staging);
std::string publish_point(const std::filesystem::path& staging,
                          const std::filesystem::path& points_dir, long id);

}  // namespace enmpc::sim
