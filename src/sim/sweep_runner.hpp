#pragma once
// Runs the missing points of a sweep on a pool of threads and, under MPI, on other ranks;
// only the calling thread writes the store. Each point's row depends on the spec and its id
// only, never on which thread or rank ran it or when.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sweep_record.hpp"
#include "sweep_spec.hpp"
#include "sweep_store.hpp"

namespace enmpc::sim {

struct SweepRunOptions {
  int threads = 1;            // local worker threads
  long trace_every = 0;       // write traces of points with id % trace_every == 0; 0 = none
  std::filesystem::path out;  // the sweep's folder: traces go to out/points/<id>/
};

struct SweepCounts {
  long total = 0;      // points of the spec
  long done = 0;       // stored, this run and before
  long failed = 0;     // stored as failed or invalid, this run
  long ran = 0;        // run by this invocation
  long unwritten = 0;  // of the failed: points whose files could not be written
};

// Other processes that run points (MPI ranks). The runner calls poll() from its own thread
// only: hand out ids from `next` and give back finished rows through `finished`.
class RemoteWorkers {
 public:
  virtual ~RemoteWorkers() = default;
  // Non-blocking: serves whatever requests arrived; returns whether anything happened.
  virtual bool poll(const std::function<std::optional<long>()>& next,
                    const std::function<void(PointRecord&&)>& finished) = 0;
  // Points handed out and not yet returned.
  virtual long outstanding() const = 0;
  // Tells every worker that there is no more work (after the last row came back).
  virtual void stop() = 0;
};

// The folder point `id` writes its traces into (out/points), or "" if it writes none.
std::string trace_dir_of(const SweepRunOptions& options, long id);

// Runs the points `todo` and stores each as it finishes. `progress` is called from the
// calling thread a few times a second and once at the end. "" or the first error (a store
// write failing stops the sweep; a failed point does not, but points whose files could not be
// written make it an error once every point is stored).
std::string run_sweep(const SweepSpec& spec, const SweepColumns& columns, SweepStore& store,
                      const std::vector<long>& todo, const SweepRunOptions& options,
                      RemoteWorkers* remote, SweepCounts& counts,
                      const std::function<void(const SweepCounts&, bool final)>& progress);

// The ids of [0, points) not in `stored` (ascending).
std::vector<long> missing_ids(long points, const std::vector<long>& stored);

}  // namespace enmpc::sim
