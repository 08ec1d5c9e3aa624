// libthrustspace_mpi.so: the MpiRunner of cli/internal/mpi_runner.h over OpenMPI (the only file
// that includes mpi.h).

#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cli/internal/mpi_runner.h"

namespace thrustspace::cli::internal {
namespace {

constexpr int kWorkTag = 1;    // rank 0 -> worker: an item index, or kStop
constexpr int kResultTag = 2;  // worker -> rank 0: [item index, then the bytes]
constexpr uint64_t kStop = ~uint64_t{0};

class OpenMpiRunner final : public MpiRunner {
 public:
  OpenMpiRunner() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      // Results up to 32 kB go eagerly over shared memory (OpenMPI's default is 4 kB, above which
      // a send waits for rank 0 to post its receive): unless the user set it.
      setenv("OMPI_MCA_btl_vader_eager_limit", "32768", 0);
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      std::atexit([] {
        int finalised = 0;
        MPI_Finalized(&finalised);
        if (!finalised) MPI_Finalize();
      });
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int Rank() const override { return rank_; }
  int Size() const override { return size_; }
  uint64_t BytesSent() const override { return bytes_; }
  void Broadcast(std::string& bytes) override {
    uint64_t size = bytes.size();
    MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    bytes.resize(size);
    // In pieces below MPI's int count.
    for (uint64_t at = 0; at < size; at += (1u << 30)) {
      const int n = static_cast<int>(std::min<uint64_t>(size - at, 1u << 30));
      MPI_Bcast(bytes.data() + at, n, MPI_BYTE, 0, MPI_COMM_WORLD);
    }
  }
  [[noreturn]] void Abort(int code) override {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();
  }

  void Run(uint64_t count, const std::function<std::string(uint64_t)>& compute,
           const std::function<void(uint64_t, std::string&&)>& consume) override {
    if (rank_ != 0) {
      Work(compute);
    } else {
      Lead(count, compute, consume);
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }

 private:
  void Work(const std::function<std::string(uint64_t)>& compute) {
    // Results leave by non-blocking sends: above MPI's eager limit a send waits for rank 0 to
    // post its receive, which it does between its own items; the worker computes on meanwhile.
    std::deque<std::pair<MPI_Request, std::string>> sending;
    const auto reap = [&] {
      while (!sending.empty()) {
        int done = 0;
        MPI_Test(&sending.front().first, &done, MPI_STATUS_IGNORE);
        if (!done) return;
        sending.pop_front();
      }
    };
    for (;;) {
      uint64_t item = 0;
      MPI_Recv(&item, 1, MPI_UINT64_T, 0, kWorkTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (item == kStop) break;
      std::string bytes(sizeof item, '\0');
      std::memcpy(bytes.data(), &item, sizeof item);
      bytes += compute(item);
      if (bytes.size() > static_cast<std::size_t>(INT32_MAX)) {
        throw std::runtime_error("audit --mpi: one work item's result exceeds 2 GiB");
      }
      bytes_ += bytes.size();
      sending.emplace_back(MPI_REQUEST_NULL, std::move(bytes));
      std::string& buffer = sending.back().second;
      MPI_Isend(buffer.data(), static_cast<int>(buffer.size()), MPI_BYTE, 0, kResultTag,
                MPI_COMM_WORLD, &sending.back().first);
      reap();
    }
    for (auto& [request, buffer] : sending) MPI_Wait(&request, MPI_STATUS_IGNORE);
  }

  // While rank 0 computes an item of its own (called from `compute` now and then): results that
  // arrived are taken and their ranks handed the next item at once, so that no worker waits for
  // rank 0's item to end.
  void Poll() override {
    if (!leading_) return;
    for (;;) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &flag, &status);
      if (!flag) return;
      Receive(status);
    }
  }

 private:
  void HandOut(int worker) {
    if (stopped_[static_cast<std::size_t>(worker)]) return;  // it was told to stop: once only
    const uint64_t item = next_ < count_ ? next_++ : kStop;
    MPI_Send(&item, 1, MPI_UINT64_T, worker, kWorkTag, MPI_COMM_WORLD);
    if (item != kStop) ++busy_;
    if (item == kStop) stopped_[static_cast<std::size_t>(worker)] = true;
  }
  void Receive(const MPI_Status& status) {
    int size = 0;
    MPI_Get_count(&status, MPI_BYTE, &size);
    std::string bytes(static_cast<std::size_t>(size), '\0');
    MPI_Recv(bytes.data(), size, MPI_BYTE, status.MPI_SOURCE, kResultTag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    uint64_t item = 0;
    std::memcpy(&item, bytes.data(), sizeof item);
    waiting_.emplace(item, bytes.substr(sizeof item));
    --busy_;
    HandOut(status.MPI_SOURCE);
  }

  void Lead(uint64_t count, const std::function<std::string(uint64_t)>& compute,
            const std::function<void(uint64_t, std::string&&)>& consume) {
    count_ = count;
    next_ = 0;
    busy_ = 0;
    waiting_.clear();  // results that arrived before an earlier item
    stopped_.assign(static_cast<std::size_t>(size_), false);
    uint64_t consumed = 0;
    const auto drain = [&] {
      for (auto it = waiting_.find(consumed); it != waiting_.end(); it = waiting_.find(consumed)) {
        consume(consumed, std::move(it->second));
        waiting_.erase(it);
        ++consumed;
      }
    };
    // Two items in flight per worker: a worker that finishes starts on the one queued while its
    // result travels (rank 0 replies from Poll, or between its own items).
    // The second only while enough items remain for rank 0 to have its share (a batch of two
    // layouts on two ranks: one each, not both queued at the worker).
    for (int worker = 1; worker < size_; ++worker) HandOut(worker);
    for (int worker = 1; worker < size_ && count_ - next_ > static_cast<uint64_t>(size_);
         ++worker) {
      HandOut(worker);
    }
    leading_ = true;
    while (consumed < count) {
      // Results first (a waiting worker is idle); otherwise rank 0 takes an item itself.
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &flag, &status);
      if (flag) {
        Receive(status);
      } else if (next_ < count) {
        const uint64_t item = next_++;
        std::string result = compute(item);
        waiting_.emplace(item, std::move(result));
      } else if (busy_ > 0) {
        MPI_Probe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &status);
        Receive(status);
      }
      drain();
    }
    leading_ = false;
    // Every worker was sent kStop when it asked for work after the last item (HandOut).
  }

  bool leading_ = false;
  uint64_t count_ = 0, next_ = 0;
  int busy_ = 0;
  std::map<uint64_t, std::string> waiting_;
  std::vector<bool> stopped_;
  int rank_ = 0;
  int size_ = 1;
  uint64_t bytes_ = 0;
};

}  // namespace
}  // namespace thrustspace::cli::internal

extern "C" thrustspace::cli::internal::MpiRunner* thrustspace_mpi_runner() {
  static thrustspace::cli::internal::OpenMpiRunner runner;
  return &runner;
}
