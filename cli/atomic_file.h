#pragma once

#include <fstream>
#include <string>

namespace thrustspace::cli {

// An output file written atomically: everything goes to a temporary file beside the target,
// renamed over it by Commit(). Destroyed uncommitted (an error, Ctrl-C), the temporary file is
// removed and the target is untouched. Opening checks that the folder is writable and throws
// geom::InputError naming the path otherwise.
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
  std::string path_;
  std::string temporary_;
  std::ofstream stream_;
  bool committed_ = false;
};

}  // namespace thrustspace::cli
