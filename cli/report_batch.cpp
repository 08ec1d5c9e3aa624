// `report LAYOUT... --out DIR`: a batch of reports, one folder per layout, with an index; spread
// past one process by layouts (--shard I/N + merge, --mpi), each layout's folder travelling as its
// files' bytes so that the merged folder is the batch's byte for byte.
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/atomic_file.h"
#include "cli/internal/mpi_runner.h"
#include "cli/output_folder.h"
#include "cli/output_guard.h"
#include "cli/report.h"
#include "cli/shard_file.h"
#include "geom/audit.h"
#include "geom/input_error.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// The folder name of each layout: its file name without extension, distinct.
std::vector<std::string> FolderNames(const std::vector<std::string>& paths) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const std::string& path : paths) {
    const std::string name = fs::path(path).stem().string();
    if (!seen.insert(name).second) {
      throw geom::InputError("LAYOUT", "",
                             "layouts with distinct file names (each report goes to DIR/NAME)",
                             "two named \"" + name + "\"");
    }
    names.push_back(name);
  }
  return names;
}

std::string Hex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out(2 * bytes.size(), '0');
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    const auto c = static_cast<unsigned char>(bytes[k]);
    out[2 * k] = digits[c >> 4];
    out[2 * k + 1] = digits[c & 15];
  }
  return out;
}

std::string FromHex(const std::string& hex) {
  const auto value = [](char c) { return c <= '9' ? c - '0' : c - 'a' + 10; };
  std::string out(hex.size() / 2, '\0');
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k] = static_cast<char>(value(hex[2 * k]) * 16 + value(hex[2 * k + 1]));
  }
  return out;
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// One layout of the batch: its index entry, and (when it travels) its folder's files.
struct Entry {
  json index;                                              // path, name, folder, met, figures
  std::vector<std::pair<std::string, std::string>> files;  // name, bytes (sorted by name)
};

ReportOptions OneLayout(const ReportOptions& o, const std::string& path, const std::string& out) {
  ReportOptions one = o;
  one.layout.path = path;
  one.out = out;
  return one;
}

json IndexEntry(const std::string& path, const std::string& folder, const ReportResult& r) {
  return {{"layout", path},        {"name", r.name},
          {"folder", folder},      {"report", folder + "/report.html"},
          {"verdicts_met", r.met}, {"figures", r.figures.size()}};
}

// The layout's report computed in a scratch folder beside `near` and read back (the scratch
// folder removed): what a shard or an MPI piece carries.
Entry Computed(const ReportOptions& o, const std::string& path, const std::string& folder,
               const std::string& near) {
  std::string scratch_template =
      (fs::path(near).parent_path().empty() ? fs::path(".") : fs::path(near).parent_path()) /
      ".thrustspace-report-XXXXXX";
  std::vector<char> buffer(scratch_template.begin(), scratch_template.end());
  buffer.push_back('\0');
  if (::mkdtemp(buffer.data()) == nullptr) {
    throw geom::InputError(near, "", "a writable folder for the shard's scratch reports",
                           "cannot create one");
  }
  const fs::path scratch(buffer.data());
  Entry entry;
  try {
    const ReportResult r = WriteReport(OneLayout(o, path, (scratch / folder).string()));
    entry.index = IndexEntry(path, folder, r);
    std::vector<std::string> names;
    for (const auto& f : fs::directory_iterator(scratch / folder)) {
      names.push_back(f.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    for (const std::string& name : names) {
      entry.files.emplace_back(name, ReadAll(scratch / folder / name));
    }
  } catch (...) {
    fs::remove_all(scratch);
    throw;
  }
  fs::remove_all(scratch);
  return entry;
}

// Record lines of an entry (one per file) and back.
std::string EntryLines(const Entry& e) {
  std::string lines;
  for (const auto& [name, bytes] : e.files) {
    lines +=
        json{{"folder", e.index.at("folder")}, {"file", name}, {"hex", Hex(bytes)}}.dump() + "\n";
  }
  return lines;
}

// The batch's folder: DIR (created; its parent must exist), each layout's report folder, then
// DIR/index.json and index.md; stdout as one process prints it. Returns the exit code.
class BatchOutputs {
 public:
  explicit BatchOutputs(const ReportOptions& o) : o_(o) {
    std::error_code error;
    if (!fs::is_directory(o.out, error)) {
      const fs::path parent = fs::path(o.out).parent_path();
      if (!parent.empty() && !fs::is_directory(parent, error)) {
        throw geom::InputError("--out", "", "a folder whose parent exists", "\"" + o.out + "\"");
      }
      if (!fs::create_directory(o.out, error) && !fs::is_directory(o.out)) {
        throw geom::InputError("--out", "", "a folder that can be created", "\"" + o.out + "\"");
      }
    }
  }
  // A layout's report folder from its files (as its own report wrote them).
  void WriteFolder(const std::string& folder, const std::map<std::string, std::string>& files) {
    OutputFolder out((fs::path(o_.out) / folder).string(), "--out");
    for (const auto& [name, bytes] : files) out.Add(name, bytes);
    out.Commit();
  }
  void Add(json index) { entries_.push_back(std::move(index)); }
  int Finish() {
    bool all = true;
    std::string md =
        "# Thrustspace reports\n\n| layout | report | verdicts | figures |\n|---|---|---|---|\n";
    for (const json& e : entries_) {
      const bool met = e.at("verdicts_met").get<bool>();
      all = all && met;
      md += "| " + e.at("name").get<std::string>() + " | [" + e.at("report").get<std::string>() +
            "](" + e.at("report").get<std::string>() + ") | " +
            (met ? "all met" : "**NOT all met**") + " | " +
            std::to_string(e.at("figures").get<std::size_t>()) + " |\n";
    }
    const json index = {
        {"format", "thrustspace-report-batch/1"}, {"reports", entries_}, {"all_verdicts_met", all}};
    AtomicFile json_file((fs::path(o_.out) / "index.json").string());
    json_file.stream() << index.dump(2) << "\n";
    AtomicFile md_file((fs::path(o_.out) / "index.md").string());
    md_file.stream() << md;
    json_file.Commit();
    md_file.Commit();
    if (o_.json) {
      std::cout << index.dump(2) << "\n";
    } else {
      for (const json& e : entries_) {
        std::printf("report of %s: %s/%s (%zu figures; verdicts %s)\n",
                    e.at("name").get<std::string>().c_str(), o_.out.c_str(),
                    e.at("report").get<std::string>().c_str(), e.at("figures").get<std::size_t>(),
                    e.at("verdicts_met").get<bool>() ? "met" : "NOT all met");
      }
      std::printf("%zu reports in %s (index.json, index.md)\n", entries_.size(), o_.out.c_str());
    }
    return o_.strict && !all ? 1 : 0;
  }

 private:
  const ReportOptions& o_;
  std::vector<json> entries_;
};

// The options that decide a batch's output, as a shard records them (not --shard, --mpi).
json ReportOptionsJson(const ReportOptions& o, const std::vector<std::string>& paths) {
  json options = {{"layouts", paths},
                  {"out", o.out},
                  {"fail", o.fail},
                  {"sphere", o.sphere ? json(*o.sphere) : json(nullptr)},
                  {"scenario", o.scenario},
                  {"samples", o.samples},
                  {"size", o.size},
                  {"json", o.json},
                  {"strict", o.strict},
                  {"mode", o.layout.mode},
                  {"policy_cache", o.policy_cache ? json(*o.policy_cache) : json(nullptr)}};
  AddSceneOptionsJson(options, o.layout.scene);
  return options;
}

ReportOptions ReportOptionsFromJson(const json& j) {
  ReportOptions o;
  o.layouts = j.at("layouts").get<std::vector<std::string>>();
  o.out = j.at("out").get<std::string>();
  o.fail = j.at("fail").get<std::string>();
  if (!j.at("sphere").is_null()) o.sphere = j.at("sphere").get<double>();
  o.scenario = j.at("scenario").get<std::string>();
  o.samples = j.at("samples").get<int>();
  o.size = j.at("size").get<std::string>();
  o.json = j.at("json").get<bool>();
  o.strict = j.at("strict").get<bool>();
  o.layout.mode = j.at("mode").get<std::string>();
  if (!j.at("policy_cache").is_null()) o.policy_cache = j.at("policy_cache").get<std::string>();
  o.layout.scene = SceneOptionsFromJson(j);
  return o;
}

int RunReportShard(const ReportOptions& o, const std::vector<std::string>& paths,
                   const std::vector<std::string>& folders) {
  if (o.shard_out.empty()) {
    throw geom::InputError("--shard-out", "", "the shard file to write beside --shard", "nothing");
  }
  const auto [shard, shards] = ParseShard(o.shard);
  const auto range = geom::audit_shard_range(paths.size(), shard, shards);
  AtomicFile file(o.shard_out);
  file.stream() << json{{"format", kShardFormat},
                        {"command", "report-batch"},
                        {"options", ReportOptionsJson(o, paths)},
                        {"input_fnv1a64", FilesFingerprint(paths)},
                        {"shard", shard},
                        {"shards", shards},
                        {"range", {range.first, range.second}},
                        {"total", paths.size()},
                        {"records", true}}
                       .dump()
                << "\n";
  Fnv1a checksum;
  uint64_t written = 0;
  json index = json::array();
  for (uint64_t k = range.first; k < range.second; ++k) {
    const Entry entry = Computed(o, paths[k], folders[k], o.shard_out);
    std::istringstream lines(EntryLines(entry));
    for (std::string line; std::getline(lines, line);) {
      checksum.Add(line + "\n");
      file.stream() << line << "\n";
      ++written;
    }
    index.push_back(entry.index);
  }
  file.stream() << json{{"summary", {{"reports", index}}},
                        {"records", written},
                        {"records_fnv1a64", checksum.Hex()}}
                       .dump()
                << "\n";
  file.Commit();
  if (o.json) {  // stdout stays one JSON object
    std::cout << json{{"shard", shard},
                      {"shards", shards},
                      {"range", {range.first, range.second}},
                      {"file", o.shard_out}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("report shard %d/%d: layouts [%llu, %llu) of %zu -> %s\n", shard, shards,
                static_cast<unsigned long long>(range.first),
                static_cast<unsigned long long>(range.second), paths.size(), o.shard_out.c_str());
  }
  return 0;
}

int RunReportMpi(const ReportOptions& o, const std::vector<std::string>& paths,
                 const std::vector<std::string>& folders) {
  internal::MpiRunner& mpi = LoadMpiRunner("report --mpi");
  std::unique_ptr<BatchOutputs> outputs;
  if (mpi.Rank() == 0) outputs = std::make_unique<BatchOutputs>(o);
  const auto compute = [&](uint64_t k) -> std::string {
    try {
      // The scratch folder in this node's temporary folder: the output folder may not be
      // shared with the other nodes (rank 0 alone writes it).
      const Entry entry =
          Computed(o, paths[k], folders[k], (fs::temp_directory_path() / "report").string());
      return entry.index.dump() + "\n" + EntryLines(entry);
    } catch (const std::exception& error) {
      std::cerr << "error: report --mpi, rank " << mpi.Rank() << ": " << error.what() << "\n";
      mpi.Abort(4);
    }
    return {};  // not reached
  };
  const auto consume = [&](uint64_t, std::string&& bytes) {
    std::istringstream in(bytes);
    std::string line;
    std::getline(in, line);
    const json index = json::parse(line);
    std::map<std::string, std::string> files;
    while (std::getline(in, line)) {
      const json f = json::parse(line);
      files[f.at("file").get<std::string>()] = FromHex(f.at("hex").get<std::string>());
    }
    outputs->WriteFolder(index.at("folder").get<std::string>(), files);
    outputs->Add(index);
  };
  mpi.Run(paths.size(), compute, consume);
  return outputs ? outputs->Finish() : 0;
}

// report LAYOUT... --checkpoint FILE: the batch's layouts in order, each one's report (index
// entry and files, every byte) saved to FILE as one line once done; a rerun of the same command
// continues after the last saved layout. Nothing is written to --out until every layout is done;
// then the folder is written from FILE, the uninterrupted batch's byte for byte, and FILE removed.
int RunReportCheckpointed(const ReportOptions& o, const std::vector<std::string>& paths,
                          const std::vector<std::string>& folders) {
  const json header = {{"format", "thrustspace-checkpoint/1"},
                       {"command", "report-batch"},
                       {"options", ReportOptionsJson(o, paths)},
                       {"input_fnv1a64", FilesFingerprint(paths)}};
  std::size_t done = 0;
  PartCheckpoint checkpoint(o.checkpoint, header, "this batch", [&](const json& part) {
    if (!part.is_object() || part.value("part", -1) != static_cast<int>(done) ||
        done >= paths.size()) {
      return false;
    }
    ++done;
    return true;
  });
  if (done > 0) {
    std::cerr << "report: resuming from " << o.checkpoint << ": " << done << " of " << paths.size()
              << " layouts done\n";
  }
  for (std::size_t k = done; k < paths.size(); ++k) {
    if (checkpoint.StopRequested(done) || CaughtSignal() != 0) {
      std::cerr << "interrupted: no output written; " << done << " of " << paths.size()
                << " layouts saved in " << o.checkpoint
                << " (rerun the same command to continue)\n";
      return 128 + (CaughtSignal() != 0 ? CaughtSignal() : SIGINT);
    }
    const Entry entry = Computed(o, paths[k], folders[k], o.checkpoint);
    json files = json::array();
    for (const auto& [name, bytes] : entry.files) files.push_back({name, Hex(bytes)});
    checkpoint.Append({{"part", k}, {"index", entry.index}, {"files", files}});
    ++done;
  }
  BatchOutputs outputs(o);
  {
    std::ifstream in(o.checkpoint, std::ios::binary);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      const json part = json::parse(line);
      std::map<std::string, std::string> files;
      for (const json& f : part.at("files")) {
        files[f.at(0).get<std::string>()] = FromHex(f.at(1).get<std::string>());
      }
      outputs.WriteFolder(part.at("index").at("folder").get<std::string>(), files);
      outputs.Add(part.at("index"));
    }
  }
  const int code = outputs.Finish();
  checkpoint.Remove();
  return code;
}

}  // namespace

int RunReportBatch(const ReportOptions& o, const std::vector<std::string>& paths) {
  const std::vector<std::string> folders = FolderNames(paths);
  if (!o.shard.empty() && o.mpi) {
    throw geom::InputError("--mpi", "", "no --shard beside --mpi", "--shard");
  }
  if (!o.checkpoint.empty() && (!o.shard.empty() || o.mpi)) {
    throw geom::InputError("--checkpoint", "", "no --shard or --mpi beside it",
                           o.mpi ? "--mpi" : "--shard");
  }
  if (!o.checkpoint.empty()) return RunReportCheckpointed(o, paths, folders);
  if (!o.shard.empty()) return RunReportShard(o, paths, folders);
  if (o.mpi) return RunReportMpi(o, paths, folders);
  BatchOutputs outputs(o);
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const std::string folder = (fs::path(o.out) / folders[k]).string();
    outputs.Add(IndexEntry(paths[k], folders[k], WriteReport(OneLayout(o, paths[k], folder))));
  }
  return outputs.Finish();
}

int MergeReportShards(const std::vector<const ShardFile*>& by_index) {
  const ShardFile& first = *by_index.front();
  const ReportOptions o = ReportOptionsFromJson(first.header.at("options"));
  if (FilesFingerprint(o.layouts) != first.header.at("input_fnv1a64").get<std::string>()) {
    throw geom::InputError(first.path, "input_fnv1a64", "the layouts the shards were computed from",
                           "layout files that have changed since");
  }
  BatchOutputs outputs(o);
  for (const ShardFile* f : by_index) {
    std::map<std::string, std::map<std::string, std::string>> folders;
    ForEachRecordLine(*f, [&](const std::string& line) {
      const json r = json::parse(line);
      folders[r.at("folder").get<std::string>()][r.at("file").get<std::string>()] =
          FromHex(r.at("hex").get<std::string>());
    });
    for (const json& index : f->footer.at("summary").at("reports")) {
      outputs.WriteFolder(index.at("folder").get<std::string>(),
                          folders[index.at("folder").get<std::string>()]);
      outputs.Add(index);
    }
  }
  return outputs.Finish();
}

}  // namespace thrustspace::cli
