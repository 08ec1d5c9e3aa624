#include "cli/shard_file.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>

#include "cli/internal/mpi_runner.h"
#include "cli/json_util.h"
#include "geom/audit.h"
#include "geom/input_error.h"
#include "geom/json_reader.h"
#include "geom/plugin.h"

namespace thrustspace::cli {

using nlohmann::json;

std::string Fnv1a::Hex() const {
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(hash_));
  return out;
}

PartCheckpoint::PartCheckpoint(std::string path, const json& header, const std::string& what,
                               const std::function<bool(const json&)>& take)
    : path_(std::move(path)) {
  if (std::filesystem::exists(path_)) {
    std::ifstream in(path_, std::ios::binary);
    std::string line;
    if (!std::getline(in, line) || json::parse(line, nullptr, false) != header) {
      throw geom::InputError(path_, "line 1",
                             "a checkpoint of " + what + " (the same command, options and layout)",
                             "a checkpoint of another run, or another file (remove it, or name "
                             "another --checkpoint)");
    }
    auto good_bytes = static_cast<std::uintmax_t>(in.tellg());
    while (std::getline(in, line) && !in.eof()) {  // at eof: a last line without its newline
      const json j = json::parse(line, nullptr, false);
      if (j.is_discarded() || !take(j)) break;  // damaged from here on: computed again
      good_bytes = static_cast<std::uintmax_t>(in.tellg());
    }
    in.close();
    std::filesystem::resize_file(path_, good_bytes);
  } else {
    std::ofstream create(path_, std::ios::binary);
    if (!(create << header.dump() << "\n")) {
      throw geom::InputError(path_, "", "a writable checkpoint file", "cannot write it");
    }
  }
  file_.open(path_, std::ios::binary | std::ios::app);
  if (!file_) throw geom::InputError(path_, "", "a writable checkpoint file", "cannot write it");
  const char* stop = std::getenv("THRUSTSPACE_STOP_AFTER_PIECES");
  stop_after_ = stop ? std::strtoull(stop, nullptr, 10) : std::numeric_limits<std::size_t>::max();
}

void PartCheckpoint::Append(const json& part) {
  file_ << part.dump() << "\n";
  file_.flush();
  if (!file_) throw std::runtime_error(path_ + ": writing the checkpoint failed");
}

void PartCheckpoint::Remove() {
  file_.close();
  std::filesystem::remove(path_);
}

std::string FileFingerprint(const std::string& path) {
  Fnv1a h;
  h.Add(geom::read_text_file(path));
  return h.Hex();
}

std::string FilesFingerprint(const std::vector<std::string>& paths) {
  Fnv1a h;
  for (const std::string& path : paths) h.Add(path + "\n" + FileFingerprint(path) + "\n");
  return h.Hex();
}

void AddSceneOptionsJson(json& options, const geom::SceneOptions& scene) {
  options["thruster_prefix"] = Optional(scene.thruster_prefix);
  options["thrust_axis"] = Optional(scene.thrust_axis);
  options["mesh_scale"] = Optional(scene.mesh_scale);
  options["snap_grid_m"] = Optional(scene.snap_grid_m);
}

geom::SceneOptions SceneOptionsFromJson(const json& options) {
  geom::SceneOptions scene;
  scene.thruster_prefix = OptionalField<std::string>(options, "thruster_prefix");
  scene.thrust_axis = OptionalField<std::string>(options, "thrust_axis");
  scene.mesh_scale = OptionalField<double>(options, "mesh_scale");
  scene.snap_grid_m = OptionalField<double>(options, "snap_grid_m");
  return scene;
}

std::pair<int, int> ParseShard(const std::string& text) {
  int i = -1, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &i, &slash, &n, &extra) != 3 || slash != '/' || n < 1 ||
      i < 0 || i >= n) {
    throw geom::InputError("--shard", "", "I/N with 0 <= I < N (e.g. 0/4: the first of four parts)",
                           "\"" + text + "\"");
  }
  return {i, n};
}

ShardFile ReadShard(const std::string& path) {
  ShardFile shard;
  shard.path = path;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw geom::InputError(path, "", "a readable shard file", "no such file");
  const auto parse = [&](const std::string& text, const std::string& what) {
    try {
      return json::parse(text);
    } catch (const json::parse_error&) {
      throw geom::InputError(path, what, "a JSON line of a thrustspace-shard/1 file",
                             "\"" + text.substr(0, 60) + "\" (a damaged shard: rerun it)");
    }
  };
  std::string line;
  if (!std::getline(in, line))
    throw geom::InputError(path, "", "a thrustspace-shard/1 file", "an empty file");
  shard.header = parse(line, "line 1");
  if (!shard.header.is_object() || shard.header.value("format", "") != kShardFormat) {
    throw geom::InputError(path, "line 1", std::string("a ") + kShardFormat + " header",
                           line.substr(0, 60));
  }
  for (const char* key : {"command", "options", "input_fnv1a64", "shard", "shards", "range"}) {
    if (!shard.header.contains(key))
      throw geom::InputError(path, std::string("line 1: ") + key, "a value", "nothing");
  }
  // Every line after the header but the last is a record; the last is the summary.
  Fnv1a checksum;
  std::string previous;
  bool have_previous = false;
  while (std::getline(in, line)) {
    if (have_previous) {
      checksum.Add(previous + "\n");
      ++shard.records;
    }
    previous = std::move(line);
    have_previous = true;
  }
  const json last = have_previous ? json::parse(previous, nullptr, false) : json();
  if (!last.is_object() || !last.contains("summary")) {
    throw geom::InputError(path, "", "a complete shard (ending in its summary line)",
                           "a file that stops early: rerun this shard");
  }
  shard.footer = last;
  // The records its summary line counts (a range of event tasks holds any number of records).
  const uint64_t expected =
      shard.header.value("records", true) ? shard.footer.value("records", uint64_t{0}) : 0;
  if (shard.records != expected || checksum.Hex() != shard.footer.value("records_fnv1a64", "")) {
    throw geom::InputError(path, "records", "the records its summary line counts and fingerprints",
                           "a damaged shard: rerun it");
  }
  return shard;
}

void ForEachRecordLine(const ShardFile& shard,
                       const std::function<void(const std::string&)>& take) {
  std::ifstream in(shard.path, std::ios::binary);
  std::string line;
  std::getline(in, line);  // the header
  for (uint64_t k = 0; k < shard.records && std::getline(in, line); ++k) take(line);
}

std::vector<ShardFile> ReadShardSet(const std::vector<std::string>& paths) {
  std::vector<ShardFile> files;
  for (const std::string& path : paths) files.push_back(ReadShard(path));
  const ShardFile& first = files.front();
  const int shards = first.header.at("shards").get<int>();
  const std::string run = first.header.at("command").get<std::string>();
  // One run: the same command, options, input and number of shards in every file.
  for (const ShardFile& f : files) {
    for (const char* key : {"command", "options", "input_fnv1a64", "shards", "total"}) {
      if (f.header.value(key, json()) != first.header.value(key, json())) {
        throw geom::InputError(
            f.path, key,
            "the same " + std::string(key) + " as " + first.path + " (a shard of one " + run + ")",
            "a foreign shard");
      }
    }
  }
  std::vector<int> by_index(static_cast<std::size_t>(shards), -1);
  for (std::size_t k = 0; k < files.size(); ++k) {
    const ShardFile& f = files[k];
    const int i = f.header.at("shard").get<int>();
    if (i < 0 || i >= shards)
      throw geom::InputError(f.path, "shard", "an index below shards", std::to_string(i));
    if (by_index[static_cast<std::size_t>(i)] >= 0) {
      throw geom::InputError(f.path, "shard", "each shard once",
                             "shard " + std::to_string(i) + " again (also " +
                                 files[static_cast<std::size_t>(by_index[i])].path + ")");
    }
    by_index[static_cast<std::size_t>(i)] = static_cast<int>(k);
  }
  std::string missing;
  for (int i = 0; i < shards; ++i) {
    if (by_index[static_cast<std::size_t>(i)] < 0)
      missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  }
  if (!missing.empty()) {
    throw geom::InputError(
        "merge", "", "all " + std::to_string(shards) + " shards of the " + run,
        "shards missing: " + missing + " (run them with --shard I/" + std::to_string(shards) + ")");
  }
  std::vector<ShardFile> ordered;
  for (int i : by_index) ordered.push_back(std::move(files[static_cast<std::size_t>(i)]));
  return ordered;
}

internal::MpiRunner& LoadMpiRunner(const std::string& what) {
  static const auto entry = [] {
    std::string error;
    void* address =
        geom::plugin_entry(internal::kMpiPluginFile, internal::kMpiPluginEntry,
                           reinterpret_cast<const void*>(&geom::audit_shard_range), error);
    return std::make_pair(reinterpret_cast<internal::MpiRunnerEntry>(address), error);
  }();
  if (entry.first == nullptr) {
    throw std::runtime_error(what +
                             ": this build has no MPI backend (install libopenmpi-dev and "
                             "rebuild): " +
                             entry.second);
  }
  return *entry.first();
}

}  // namespace thrustspace::cli
