#pragma once

// The MPI backend of `audit --mpi`, a plugin (libthrustspace_mpi.so, cli/mpi_plugin.cpp) loaded on
// first use, so that no other command loads OpenMPI. Not installed as a header.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace thrustspace::cli::internal {

inline constexpr const char* kMpiPluginFile = "libthrustspace_mpi.so";
inline constexpr const char* kMpiPluginEntry = "thrustspace_mpi_runner";

// Work items 0..count-1 spread over the ranks with dynamic balancing: rank 0 hands the next item
// to whichever rank finishes, and computes items itself while no result is waiting. `compute`
// runs on every rank (its result travels to rank 0 as bytes); `consume` runs on rank 0 alone, in
// item order, as soon as the items before have arrived.
class MpiRunner {
 public:
  virtual ~MpiRunner() = default;
  virtual int Rank() const = 0;
  virtual int Size() const = 0;
  virtual void Run(uint64_t count, const std::function<std::string(uint64_t)>& compute,
                   const std::function<void(uint64_t, std::string&&)>& consume) = 0;
  // From `compute` now and then (on the thread that called Run): on rank 0, takes the results
  // that arrived and hands their ranks the next item, so that none waits for rank 0's own item
  // to end; nothing on other ranks.
  virtual void Poll() = 0;
  // Rank 0's `bytes` to every rank (a collective: every rank calls it).
  virtual void Broadcast(std::string& bytes) = 0;
  // Bytes sent to rank 0 so far (results), for the benchmark's traffic figure.
  virtual uint64_t BytesSent() const = 0;
  // Ends the run on every rank with this exit code (MPI_Abort): a rank that fails cannot leave
  // the others waiting.
  [[noreturn]] virtual void Abort(int code) = 0;
};

// MPI_Init on the first call (MPI_Finalize at exit); the process's runner.
using MpiRunnerEntry = MpiRunner* (*)();

}  // namespace thrustspace::cli::internal
