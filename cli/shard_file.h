#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "geom/scene.h"

namespace thrustspace::cli {

// Shard files (thrustspace-shard/1), written by `audit --shard I/N` and `simulate[-6dof]
// --fail-all K --shard I/N` and combined by `merge`: a header line (format, command, the options
// that decide the output, the input's fingerprint, shard, shards, range, total, records), one line
// per record, and a summary line last ({"summary", "records", "records_fnv1a64", "seconds"}).

inline constexpr const char* kShardFormat = "thrustspace-shard/1";

// FNV-1a, 64 bits, as 16 hex digits: the input's and the records' fingerprint in a shard file.
class Fnv1a {
 public:
  void Add(const std::string& bytes) {
    for (unsigned char c : bytes) hash_ = (hash_ ^ c) * 0x100000001b3ULL;
  }
  std::string Hex() const;

 private:
  uint64_t hash_ = 0xcbf29ce484222325ULL;
};

// The fingerprint of a file's bytes (the input a shard was computed from).
std::string FileFingerprint(const std::string& path);
// A batch's: every file's path and fingerprint, in order.
std::string FilesFingerprint(const std::vector<std::string>& paths);

// The scene flags in a shard's options (keys thruster_prefix, thrust_axis, mesh_scale,
// snap_grid_m; null when not given), and back.
void AddSceneOptionsJson(nlohmann::json& options, const geom::SceneOptions& scene);
geom::SceneOptions SceneOptionsFromJson(const nlohmann::json& options);

// "I/N" as (I, N), 0 <= I < N; InputError naming --shard otherwise.
std::pair<int, int> ParseShard(const std::string& text);

struct ShardFile {
  std::string path;
  nlohmann::json header;
  nlohmann::json footer;
  uint64_t records = 0;  // record lines between header and footer
};

// Checks a shard file in one streaming pass (shard files of big runs are large): its header, its
// summary line last, and its records counted and fingerprinted against that line.
ShardFile ReadShard(const std::string& path);

// The record lines of a checked shard, streamed.
void ForEachRecordLine(const ShardFile& shard, const std::function<void(const std::string&)>& take);

// Every shard file of one run, checked (same command, options, input and number of shards; each
// shard once; none missing), in shard order. InputError naming the file otherwise (exit 3).
std::vector<ShardFile> ReadShardSet(const std::vector<std::string>& paths);

// A checkpoint of consecutive parts (thrustspace-checkpoint/1): a header line (the command, the
// options that decide its output, the input's fingerprint), then one flushed JSON line per part
// saved. Opening an existing file checks its header (InputError naming the file and line 1,
// `what` naming the run: "this sweep"), hands each complete part line to `take` in order until it
// returns false or a line is cut short (a kill mid-write), and cuts the file after the last one
// taken; a new file gets the header. THRUSTSPACE_STOP_AFTER_PIECES=K (a test aid) makes
// StopRequested true once K parts are saved, as an interrupt would.
class PartCheckpoint {
 public:
  PartCheckpoint(std::string path, const nlohmann::json& header, const std::string& what,
                 const std::function<bool(const nlohmann::json&)>& take);
  void Append(const nlohmann::json& part);  // one line, flushed; std::runtime_error on failure
  bool StopRequested(std::size_t saved) const { return saved >= stop_after_; }
  void Remove();  // once the outputs are written
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream file_;
  std::size_t stop_after_;
};

namespace internal {
class MpiRunner;
}
// The MPI backend (cli/internal/mpi_runner.h), loaded on first use; std::runtime_error naming
// `what` ("audit --mpi") when this build has none.
internal::MpiRunner& LoadMpiRunner(const std::string& what);

}  // namespace thrustspace::cli
