#include "cli/output_folder.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <system_error>

#include "cli/atomic_file.h"
#include "geom/input_error.h"

namespace thrustspace::cli {

namespace fs = std::filesystem;

OutputFolder::OutputFolder(std::string path, const std::string& flag) : path_(std::move(path)) {
  const fs::path target(path_);
  if (path_.empty()) throw geom::InputError(flag, "", "an output folder", "\"\"");
  if (fs::exists(target) && !fs::is_directory(target)) {
    throw geom::InputError(flag, "", "an output folder", "the file " + path_);
  }
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(parent)) {
    throw geom::InputError(flag, "", "an output folder whose parent exists",
                           "no folder " + parent.string());
  }
}

void OutputFolder::Add(std::string name, std::string bytes) {
  files_.emplace_back(std::move(name), std::move(bytes));
}

std::vector<std::string> OutputFolder::Commit() {
  const fs::path folder(path_);
  bool created = false;
  if (!fs::is_directory(folder)) {
    std::error_code error;
    created = fs::create_directory(folder, error);
    if (error) {
      throw geom::InputError(path_, "", "a folder that can be created", error.message());
    }
  }
  std::vector<std::string> written;
  try {
    std::vector<std::unique_ptr<AtomicFile>> pending;
    for (const auto& [name, bytes] : files_) {
      pending.push_back(std::make_unique<AtomicFile>((folder / name).string()));
      pending.back()->stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    for (auto& file : pending) {
      file->Commit();
      written.push_back(file->path());
    }
  } catch (...) {
    for (const std::string& file : written) std::remove(file.c_str());
    if (created) {
      std::error_code ignored;
      fs::remove(folder, ignored);
    }
    throw;
  }
  return written;
}

std::vector<std::string> OutputPaths(const std::string& dir, const std::vector<std::string>& names) {
  std::vector<std::string> paths;
  for (const std::string& name : names) paths.push_back((std::filesystem::path(dir) / name).string());
  return paths;
}

bool CommitWithSummary(OutputFolder& folder, const std::string& summary_json, bool print_json) {
  folder.Add("summary.json", summary_json + "\n");
  folder.Commit();
  if (print_json) std::cout << summary_json << "\n";
  return print_json;
}

}  // namespace thrustspace::cli
