#include "cli/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "geom/input_error.h"

namespace thrustspace::cli {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const std::filesystem::path target(path_);
  const std::filesystem::path folder =
      target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  if (!std::filesystem::is_directory(folder)) {
    throw geom::InputError(path_, "", "an output path in an existing folder",
                           "no folder " + folder.string());
  }
  temporary_ = (folder / ("." + target.filename().string() + ".tmp." +
                          std::to_string(::getpid())))
                   .string();
  stream_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!stream_) {
    throw geom::InputError(path_, "", "a writable output location",
                           std::string("\"") + std::strerror(errno) + "\"");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    stream_.close();
    std::remove(temporary_.c_str());
  }
}

void AtomicFile::Commit() {
  stream_.flush();
  if (!stream_) {
    throw geom::InputError(path_, "", "room to write the output", "a write error");
  }
  stream_.close();
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    std::remove(temporary_.c_str());
    throw geom::InputError(path_, "", "a replaceable output file",
                           std::string("\"") + std::strerror(errno) + "\"");
  }
  committed_ = true;
}

}  // namespace thrustspace::cli
