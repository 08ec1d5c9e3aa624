#pragma once

#include <fstream>
#include <string>

#include "cli/output_guard.h"

namespace thrustspace::cli {

// An output file written atomically: everything goes to a unique temporary file beside the target,
// renamed over it by Commit(). Destroyed uncommitted (an error, Ctrl-C), the temporary file is
// removed and the target is untouched; a signal removes it too (cli/output_guard.h).
// The target must be a regular file or a new name: a device, a FIFO, a socket or a folder is
// refused (geom::InputError naming the path), so that `--out /dev/null` never replaces a device
// with a file; a symbolic link is followed and the file it names is replaced (the link stays).
// Opening checks that the folder is writable and throws geom::InputError naming the path otherwise.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return stream_; }
  const std::string& path() const { return path_; }
  void Commit();

 private:
  std::string path_;    // as given
  std::string target_;  // what is replaced: path_ with a final symlink resolved
  std::string temporary_;
  TemporaryPath guard_;
  std::ofstream stream_;
  bool committed_ = false;
};

// `path` resolved as an output target: a final symbolic link followed (it must name an existing
// file), and refused with geom::InputError naming `path` when it exists and is not of `wanted`
// type (a regular file; or a folder, when `folder` is true).
std::string OutputTarget(const std::string& path, bool folder);

// What AtomicFile's constructor checks, without creating anything: `path` is an output file in an
// existing folder (else geom::InputError naming it). Commands call it before their work, so that a
// bad --out fails at once. Returns OutputTarget(path, false).
std::string CheckOutputFile(const std::string& path);

}  // namespace thrustspace::cli
