#include "sweep_mpi.hpp"

#include <cstdlib>

#ifdef ENMPC_WITH_MPI
#include <mpi.h>

#include <cstdio>
#include <vector>
#endif

namespace enmpc::sim {

bool mpi_launched() {
#ifdef ENMPC_WITH_MPI
  // OpenMPI's mpirun, PMIx (OpenMPI 4/5, Slurm srun --mpi=pmix), PMI-1/2 (srun, MPICH).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(name)) return true;
#endif
  return false;
}

int launcher_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* value = std::getenv(name)) return std::atoi(value);
  return 0;
}

#ifndef ENMPC_WITH_MPI

bool mpi_available() {
  return false;
}
MpiSession::MpiSession() = default;
MpiSession::~MpiSession() = default;
bool MpiSession::all(bool ok) const {
  return ok;
}
std::string MpiSession::broadcast(const std::string& text) const {
  return text;
}
std::unique_ptr<RemoteWorkers> mpi_workers(const MpiSession&) {
  return nullptr;
}
void mpi_worker_loop(const SweepSpec&, const SweepColumns&, const SweepRunOptions&) {}

#else

namespace {

constexpr int kRequest = 1;  // worker -> 0: the row of its last point (empty at first)
constexpr int kWork = 2;     // 0 -> worker: one point id (int64)
constexpr int kStop = 3;     // 0 -> worker: no more work

std::vector<std::uint8_t> receive_bytes(int source, int tag, int* from) {
  MPI_Status status;
  MPI_Probe(source, tag, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, tag, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  if (from) *from = status.MPI_SOURCE;
  return bytes;
}

class MpiWorkers final : public RemoteWorkers {
 public:
  explicit MpiWorkers(int size)
      : waiting_(static_cast<std::size_t>(size), false),
        started_(static_cast<std::size_t>(size), false) {}

  bool poll(const std::function<std::optional<long>()>& next,
            const std::function<void(PointRecord&&)>& finished) override {
    bool any = false;
    while (true) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kRequest, MPI_COMM_WORLD, &flag, &status);
      if (!flag) return any;
      any = true;
      int worker = 0;
      const std::vector<std::uint8_t> bytes = receive_bytes(status.MPI_SOURCE, kRequest, &worker);
      serve(worker, bytes, next, finished);
    }
  }

  long outstanding() const override { return outstanding_; }

  void stop() override {
    for (std::size_t worker = 1; worker < waiting_.size(); ++worker) {
      if (!waiting_[worker]) {
        // It has not asked yet (nothing is outstanding): take its first request.
        receive_bytes(static_cast<int>(worker), kRequest, nullptr);
      }
      MPI_Send(nullptr, 0, MPI_BYTE, static_cast<int>(worker), kStop, MPI_COMM_WORLD);
    }
  }

 private:
  void serve(int worker, const std::vector<std::uint8_t>& bytes,
             const std::function<std::optional<long>()>& next,
             const std::function<void(PointRecord&&)>& finished) {
    started_[worker] = true;
    if (!bytes.empty()) {
      PointRecord record;
      --outstanding_;
      if (decode_record(bytes, record)) {
        finished(std::move(record));
      } else {
        std::fprintf(stderr, "enmpc sweep: rank %d sent an unreadable row; it will be missing\n",
                     worker);
      }
    }
    if (std::optional<long> id = next()) {
      const long long value = *id;
      MPI_Send(&value, 1, MPI_LONG_LONG, worker, kWork, MPI_COMM_WORLD);
      ++outstanding_;
      waiting_[worker] = false;
    } else {
      waiting_[worker] = true;  // answered with kStop in stop()
    }
  }

  std::vector<bool> waiting_;
  std::vector<bool> started_;
  long outstanding_ = 0;
};

}  // namespace

bool mpi_available() {
  return true;
}

MpiSession::MpiSession() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  MPI_Finalize();
}

bool MpiSession::all(bool ok) const {
  int mine = ok ? 1 : 0, every = 0;
  MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return every == 1;
}

std::string MpiSession::broadcast(const std::string& text) const {
  long long size = static_cast<long long>(text.size());
  MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string out = rank_ == 0 ? text : std::string(static_cast<std::size_t>(size), '\0');
  MPI_Bcast(out.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
}

std::unique_ptr<RemoteWorkers> mpi_workers(const MpiSession& session) {
  if (session.size() < 2) return nullptr;
  return std::make_unique<MpiWorkers>(session.size());
}

void mpi_worker_loop(const SweepSpec& spec, const SweepColumns& columns,
                     const SweepRunOptions& options) {
  std::vector<std::uint8_t> row;
  while (true) {
    MPI_Send(row.data(), static_cast<int>(row.size()), MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
    MPI_Status status;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG == kStop) {
      MPI_Recv(nullptr, 0, MPI_BYTE, 0, kStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      return;
    }
    long long id = 0;
    MPI_Recv(&id, 1, MPI_LONG_LONG, 0, kWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::string write_error;
    const PointRecord record = run_point(spec, columns, static_cast<long>(id),
                                         trace_dir_of(options, static_cast<long>(id)), write_error);
    if (!write_error.empty()) std::fprintf(stderr, "enmpc sweep: %s\n", write_error.c_str());
    row = encode_record(record);
  }
}

#endif

}  // namespace enmpc::sim
