#pragma once

#include <atomic>
#include <string>

namespace thrustspace::cli {

// What guards the CLI's outputs against signals and what lets tests inject faults into writing
// them.
//
// Temporaries: every temporary file or folder an output is written to is registered here until it
// is renamed into place or removed. SIGINT, SIGTERM and SIGHUP remove every registered temporary
// (files first, then folders; async-signal-safe unlink and rmdir) and end the process with the
// signal's usual status, unless a command has asked to be told instead (WatchSignals), as the audit
// does to stop its workers and clean up itself. Installed once by main() (InstallSignalGuard).
void InstallSignalGuard();
// A registration that lasts as long as this object. `is_folder` folders are removed after files.
class TemporaryPath {
 public:
  TemporaryPath() = default;
  TemporaryPath(const std::string& path, bool is_folder);
  ~TemporaryPath();
  TemporaryPath(TemporaryPath&& other) noexcept : slot_(other.slot_) { other.slot_ = -1; }
  TemporaryPath& operator=(TemporaryPath&& other) noexcept {
    if (this != &other) {
      Release();
      slot_ = other.slot_;
      other.slot_ = -1;
    }
    return *this;
  }
  // Forget the path (it was renamed into place, or removed).
  void Release();

 private:
  int slot_ = -1;
};

// While a SignalWatch lives, SIGINT/SIGTERM/SIGHUP only set the returned number (the signal) and
// the command winds down by itself; 0 while no signal came.
class SignalWatch {
 public:
  SignalWatch();
  ~SignalWatch();
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;
  int signal() const;  // 0, or the signal that came
  // Becomes true when a signal came (for libraries that take a cancel flag).
  const std::atomic<bool>* cancelled() const;
  // The exit status for the signal that came: 128 + its number.
  int exit_code() const { return 128 + signal(); }
};

// What a SignalWatch was told, for code below the command that holds it: the signal (0: none)
// and a flag for libraries that take a cancel flag.
int CaughtSignal();
const std::atomic<bool>* SignalCancelFlag();

// Fault injection for tests: THRUSTSPACE_INJECT_FAULT=KIND:N makes the N-th operation of KIND
// (write, rename, link; counted from 1 within the process) fail as if the disk had refused it;
// KIND signal raises SIGTERM at the N-th file an output folder writes.
// Returns true when this call is the one to fail.
bool InjectedFault(const char* kind);

// The file type of `path` in words when it exists and is not a regular file or a folder as wanted
// ("a character device", "a FIFO", "a socket", "a folder", "a block device"); "" otherwise. Does
// not follow a final symlink when `follow` is false.
std::string SpecialFileType(const std::string& path, bool follow);

}  // namespace thrustspace::cli
