#pragma once

#include <string>
#include <utility>
#include <vector>

namespace thrustspace::cli {

// A command's output folder, written as one transaction: files are collected in memory, then
// Commit() writes all of them into a new temporary folder beside the target and only when every
// one is complete swaps it with the old folder in one atomic rename (Linux RENAME_EXCHANGE). Until
// that moment the old folder is untouched, so a full disk, an error or a signal
// (cli/output_guard.h) leaves the previous run's files exactly as they were and no temporaries.
// Files of the old folder that this command does not write are kept (hard-linked into the new one);
// anything else in the way (a folder or a device where an output or another entry is) is refused
// before any work.
class OutputFolder {
 public:
  // Throws geom::InputError naming `flag` when the parent folder is missing or `path` is a file.
  OutputFolder(std::string path, const std::string& flag);

  void Add(std::string name, std::string bytes);
  // Returns the written paths, in the order added.
  std::vector<std::string> Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::pair<std::string, std::string>> files_;
};

// dir/name for each name, in order (the "files" list of a summary).
std::vector<std::string> OutputPaths(const std::string& dir, const std::vector<std::string>& names);

// Adds summary.json (the summary and a newline), commits the folder and, with `print_json`,
// prints the summary on stdout. Returns print_json.
bool CommitWithSummary(OutputFolder& folder, const std::string& summary_json, bool print_json);

}  // namespace thrustspace::cli
