#pragma once

#include <cstdint>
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

namespace internal {
class MpiRunner;
}
// The MPI backend (cli/internal/mpi_runner.h), loaded on first use; std::runtime_error naming
// `what` ("audit --mpi") when this build has none.
internal::MpiRunner& LoadMpiRunner(const std::string& what);

}  // namespace thrustspace::cli
