#include "sweep_runner.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include <fmt/format.h>

namespace enmpc::sim {

std::string trace_dir_of(const SweepRunOptions& options, long id) {
  if (options.trace_every <= 0 || id % options.trace_every != 0) return {};
  return (options.out / "points").string();
}

std::vector<long> missing_ids(long points, const std::vector<long>& stored) {
  std::vector<long> todo;
  std::size_t s = 0;
  for (long id = 0; id < points; ++id) {
    while (s < stored.size() && stored[s] < id) ++s;
    if (s < stored.size() && stored[s] == id) continue;
    todo.push_back(id);
  }
  return todo;
}

namespace {

bool is_failure(const PointRecord& record, const SweepColumns& columns) {
  const int status = columns.index_of("status");
  const auto* s = std::get_if<std::string>(&record.cells[status]);
  return !s || *s != "ok";
}

// The reason a point's files could not be written, or "".
std::string unwritten(const PointRecord& record, const SweepColumns& columns) {
  const auto* f = std::get_if<std::string>(&record.cells[columns.index_of("failure")]);
  return f && f->starts_with(kOutputsNotWritten) ? f->substr(std::string(kOutputsNotWritten).size())
                                                 : std::string();
}

}  // namespace

std::string run_sweep(const SweepSpec& spec, const SweepColumns& columns, SweepStore& store,
                      const std::vector<long>& todo, const SweepRunOptions& options,
                      RemoteWorkers* remote, SweepCounts& counts,
                      const std::function<void(const SweepCounts&, bool final)>& progress) {
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<PointRecord> finished;
  std::atomic<std::size_t> next_index{0};
  std::atomic<bool> stopping{false};
  std::string first_unwritten;

  // Ids are handed out in ascending order to threads and ranks alike.
  const auto next = [&]() -> std::optional<long> {
    if (stopping) return std::nullopt;
    const std::size_t i = next_index.fetch_add(1);
    if (i >= todo.size()) return std::nullopt;
    return todo[i];
  };

  std::vector<std::thread> workers;
  for (int t = 0; t < options.threads; ++t)
    workers.emplace_back([&] {
      while (std::optional<long> id = next()) {
        std::string write_error;
        PointRecord record = run_point(spec, columns, *id, trace_dir_of(options, *id), write_error);
        std::lock_guard lock(mutex);
        finished.push_back(std::move(record));
        ready.notify_one();
      }
    });

  std::string error;
  const auto store_one = [&](PointRecord&& record) {
    if (!error.empty()) return;
    if (!store.insert(record, error)) {
      stopping = true;
      return;
    }
    ++counts.done;
    ++counts.ran;
    if (is_failure(record, columns)) ++counts.failed;
    if (std::string why = unwritten(record, columns); !why.empty()) {
      if (counts.unwritten++ == 0) first_unwritten = why;
    }
  };

  using Clock = std::chrono::steady_clock;
  auto last_report = Clock::now();
  while (true) {
    const bool active = remote && remote->poll(next, store_one);
    std::deque<PointRecord> batch;
    {
      std::unique_lock lock(mutex);
      if (finished.empty() && !active)
        ready.wait_for(lock, std::chrono::milliseconds(remote ? 1 : 200));
      batch.swap(finished);
    }
    for (PointRecord& record : batch) store_one(std::move(record));
    if (Clock::now() - last_report > std::chrono::milliseconds(200)) {
      progress(counts, false);
      last_report = Clock::now();
    }
    // Every id handed out and every remote row back: only the threads' last points remain.
    if ((next_index.load() >= todo.size() || stopping) && (!remote || remote->outstanding() == 0))
      break;
  }
  for (std::thread& w : workers) w.join();
  for (PointRecord& record : finished) store_one(std::move(record));
  if (remote) remote->stop();
  progress(counts, true);
  if (error.empty() && counts.unwritten > 0)
    error = fmt::format(
        "{} point(s) could not write their files (the first: {}): they are stored as failed, "
        "and --resume runs them again",
        counts.unwritten, first_unwritten);
  return error;
}

}  // namespace enmpc::sim
