#include "cli/output_folder.h"

#include <fcntl.h>
#include <stdio.h>  // renameat2
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <system_error>

#include "cli/atomic_file.h"
#include "cli/output_guard.h"
#include "geom/input_error.h"

namespace thrustspace::cli {

namespace fs = std::filesystem;

namespace {

std::string Errno() { return std::string("\"") + std::strerror(errno) + "\""; }

// Removes what a temporary folder holds (plain entries only: it holds nothing else) and the folder.
void RemoveFolder(const fs::path& folder) {
  std::error_code ignored;
  for (const auto& entry : fs::directory_iterator(folder, ignored)) ::unlink(entry.path().c_str());
  ::rmdir(folder.c_str());
}

// The entries of an existing output folder that this commit does not write, checked to be
// regular files or symbolic links (kept by hard link or copy); anything else is refused.
std::vector<fs::path> KeptEntries(const fs::path& folder, const std::set<std::string>& written,
                                  const std::string& shown) {
  std::vector<fs::path> kept;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    const fs::file_status status = entry.symlink_status();
    const bool plain = fs::is_regular_file(status) || fs::is_symlink(status);
    if (written.count(name)) {
      if (!fs::is_regular_file(status)) {
        throw geom::InputError((fs::path(shown) / name).string(), "",
                               "a regular file this command may replace",
                               SpecialFileType(entry.path().string(), false));
      }
      continue;
    }
    if (!plain) {
      throw geom::InputError(shown, "",
                             "an output folder holding only files (it is replaced as a whole)",
                             SpecialFileType(entry.path().string(), false) + " \"" + name + "\"");
    }
    kept.push_back(entry.path());
  }
  if (error) throw geom::InputError(shown, "", "a readable output folder", error.message());
  return kept;
}

// Puts `fresh` at `target`; with `replacing`, the old `target` ends at `fresh`. One atomic
// renameat2 where the file system has it; elsewhere two renames (the old folder moved aside
// first, and moved back if the second fails). False with errno set on failure.
bool Swap(const fs::path& fresh, const fs::path& target, bool replacing) {
  const unsigned flags = replacing ? RENAME_EXCHANGE : RENAME_NOREPLACE;
  if (::renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, target.c_str(), flags) == 0) return true;
  if (errno != EINVAL && errno != ENOSYS) return false;
  if (!replacing) return ::rename(fresh.c_str(), target.c_str()) == 0;
  const fs::path aside = fresh.string() + ".old";
  if (::rename(target.c_str(), aside.c_str()) != 0) return false;
  if (::rename(fresh.c_str(), target.c_str()) != 0) {
    const int saved = errno;
    ::rename(aside.c_str(), target.c_str());
    errno = saved;
    return false;
  }
  ::rename(aside.c_str(), fresh.c_str());  // to be cleaned up with the temporaries' name
  return true;
}

}  // namespace

OutputFolder::OutputFolder(std::string path, const std::string& flag) : path_(std::move(path)) {
  if (path_.empty()) throw geom::InputError(flag, "", "an output folder", "\"\"");
  const fs::path target(path_);
  const std::string type = SpecialFileType(path_, true);
  if (fs::exists(target) && !fs::is_directory(target)) {
    throw geom::InputError(flag, "", "an output folder",
                           (type.empty() ? "the file" : type) + std::string(" ") + path_);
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
  const fs::path target(OutputTarget(path_, true));
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const bool replacing = fs::is_directory(target);
  std::set<std::string> names;
  for (const auto& [name, bytes] : files_) names.insert(name);
  const std::vector<fs::path> kept =
      replacing ? KeptEntries(target, names, path_) : std::vector<fs::path>{};

  // 1. The new folder, complete, beside the old one.
  std::string pattern = (parent / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (::mkdtemp(buffer.data()) == nullptr) {
    throw geom::InputError(path_, "", "a folder that can be created", Errno());
  }
  const fs::path fresh(buffer.data());
  TemporaryPath folder_guard(fresh.string(), true);
  std::vector<TemporaryPath> file_guards;
  try {
    if (replacing) {
      struct stat info {};
      if (::stat(target.c_str(), &info) == 0) ::chmod(fresh.c_str(), info.st_mode & 07777);
    } else {
      const mode_t mask = ::umask(0);
      ::umask(mask);
      ::chmod(fresh.c_str(), 0777 & ~mask);
    }
    for (const auto& [name, bytes] : files_) {
      const fs::path file = fresh / name;
      file_guards.emplace_back(file.string(), false);
      if (InjectedFault("signal")) ::raise(SIGTERM);  // tests: a signal in the middle of a commit
      std::ofstream out(file, std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      out.close();
      if (!out || InjectedFault("write")) {
        throw geom::InputError((fs::path(path_) / name).string(), "", "room to write the output",
                               "a write error");
      }
    }
    for (const fs::path& entry : kept) {
      const fs::path copy = fresh / entry.filename();
      file_guards.emplace_back(copy.string(), false);
      std::error_code error;
      if (fs::is_symlink(fs::symlink_status(entry))) {
        fs::copy_symlink(entry, copy, error);
      } else if (InjectedFault("link") || ::link(entry.c_str(), copy.c_str()) != 0) {
        error = std::error_code(errno ? errno : EIO, std::generic_category());
      }
      if (error) {
        throw geom::InputError((fs::path(path_) / entry.filename()).string(), "",
                               "a file that can be kept in the new folder", error.message());
      }
    }
    // 2. The swap: one atomic rename; the old folder is now at the temporary name.
    errno = 0;
    const bool injected = InjectedFault("rename");
    if (injected || !Swap(fresh, target, replacing)) {
      throw geom::InputError(path_, "", "an output folder that can be replaced",
                             injected ? "an injected fault" : Errno());
    }
  } catch (...) {
    RemoveFolder(fresh);
    throw;
  }
  // 3. The old folder's files, now garbage (what was kept lives on through its hard link).
  if (replacing) RemoveFolder(fresh);
  std::vector<std::string> written;
  for (const auto& [name, bytes] : files_) written.push_back((fs::path(path_) / name).string());
  return written;
}

std::vector<std::string> OutputPaths(const std::string& dir,
                                     const std::vector<std::string>& names) {
  std::vector<std::string> paths;
  for (const std::string& name : names)
    paths.push_back((std::filesystem::path(dir) / name).string());
  return paths;
}

bool CommitWithSummary(OutputFolder& folder, const std::string& summary_json, bool print_json) {
  folder.Add("summary.json", summary_json + "\n");
  folder.Commit();
  if (print_json) std::cout << summary_json << "\n";
  return print_json;
}

}  // namespace thrustspace::cli
