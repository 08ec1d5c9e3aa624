#include "cli/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "geom/input_error.h"

namespace thrustspace::cli {

namespace fs = std::filesystem;

std::string OutputTarget(const std::string& path, bool folder) {
  std::string target = path;
  std::error_code error;
  if (fs::is_symlink(fs::symlink_status(path, error))) {
    const fs::path resolved = fs::canonical(path, error);
    if (error) {
      throw geom::InputError(path, "", "a symbolic link to an existing file or a plain name",
                             "a link that names nothing");
    }
    target = resolved.string();
  }
  const std::string type = SpecialFileType(target, true);
  if (!type.empty() && !(folder && type == "a folder")) {
    throw geom::InputError(path, "",
                           folder ? "an output folder (or a new name)"
                                  : "a regular file or a new file name (a device, FIFO or "
                                    "socket is never replaced)",
                           type);
  }
  if (folder && fs::exists(target) && !fs::is_directory(target)) {
    throw geom::InputError(path, "", "an output folder (or a new name)", "the file " + path);
  }
  return target;
}

std::string CheckOutputFile(const std::string& path) {
  const std::string target = OutputTarget(path, false);
  const fs::path folder = fs::path(target).parent_path();
  if (!fs::is_directory(folder.empty() ? fs::path(".") : folder)) {
    throw geom::InputError(path, "", "an output path in an existing folder",
                           "no folder " + (folder.empty() ? std::string(".") : folder.string()));
  }
  return target;
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  target_ = CheckOutputFile(path_);
  const fs::path target(target_);
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  // A unique name, so that two outputs of one run naming the same file do not share a temporary.
  std::string pattern = (folder / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    throw geom::InputError(path_, "", "a writable output location",
                           std::string("\"") + std::strerror(errno) + "\"");
  }
  temporary_ = name.data();
  guard_ = TemporaryPath(temporary_, false);
  // The permissions a newly created file would have (mkstemp makes it 0600), or the target's own.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  struct stat existing {};
  ::fchmod(fd,
           ::stat(target_.c_str(), &existing) == 0 ? (existing.st_mode & 07777) : (0666 & ~mask));
  ::close(fd);
  stream_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!stream_) {
    std::remove(temporary_.c_str());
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
  if (!stream_ || InjectedFault("write")) {
    throw geom::InputError(path_, "", "room to write the output", "a write error");
  }
  stream_.close();
  const bool injected = InjectedFault("rename");
  if (injected || std::rename(temporary_.c_str(), target_.c_str()) != 0) {
    const std::string reason = injected ? "an injected fault" : std::strerror(errno);
    throw geom::InputError(path_, "", "a replaceable output file", "\"" + reason + "\"");
  }
  guard_.Release();
  committed_ = true;
}

}  // namespace thrustspace::cli
