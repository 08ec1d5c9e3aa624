#pragma once

#include <string>
#include <utility>
#include <vector>

namespace thrustspace::cli {

// A command's output folder, written all at once: files are collected in memory, then Commit()
// creates the folder (its parent must exist), writes every file to a temporary beside its target
// and only then renames them all into place. An error before Commit(), or while writing, leaves no
// partial files (and removes the folder again when Commit() created it).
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
