#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace thrustspace::testing {

// Every regular file directly in `folder`, by name, with its bytes.
inline std::map<std::string, std::string> Snapshot(const std::string& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.is_regular_file())
      files[entry.path().filename().string()] = ReadBytes(entry.path().string());
  }
  return files;
}

// Every regular file under `folder`, by path relative to it, with its bytes.
inline std::map<std::string, std::string> TreeSnapshot(const std::string& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) {
      files[std::filesystem::relative(entry.path(), folder).string()] =
          ReadBytes(entry.path().string());
    }
  }
  return files;
}

// Names in `folder` that look like the CLI's temporaries (".NAME.tmp.XXXXXX", cli/output_guard.h).
inline std::vector<std::string> Temporaries(const std::string& folder) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) found.push_back(name);
  }
  return found;
}

}  // namespace thrustspace::testing
