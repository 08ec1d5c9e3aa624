#include "cli/output_guard.h"

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace thrustspace::cli {
namespace {

// A fixed table, so that the signal handler reads it without allocating or locking: a slot is
// claimed by a compare-and-swap of its state, filled, then published.
constexpr int kSlots = 512;
constexpr std::size_t kPathBytes = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kFile = 2, kFolder = 3 };
struct Slot {
  std::atomic<int> state{kFree};
  char path[kPathBytes];
};
std::array<Slot, kSlots> g_slots;
std::atomic<int> g_watchers{0};
std::atomic<int> g_signal{0};
std::atomic<bool> g_cancelled{false};

void RemoveTemporaries(int kind) {
  for (Slot& slot : g_slots) {
    if (slot.state.load() != kind) continue;
    if (kind == kFile) {
      ::unlink(slot.path);
    } else {
      ::rmdir(slot.path);
    }
  }
}

extern "C" void OnSignal(int number) {
  if (g_watchers.load() > 0) {
    int expected = 0;
    g_signal.compare_exchange_strong(expected, number);
    g_cancelled.store(true);
    return;
  }
  RemoveTemporaries(kFile);
  RemoveTemporaries(kFolder);
  std::signal(number, SIG_DFL);
  ::raise(number);
}

}  // namespace

void InstallSignalGuard() {
  for (int number : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction action {};
    action.sa_handler = OnSignal;
    sigemptyset(&action.sa_mask);
    for (int other : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&action.sa_mask, other);
    ::sigaction(number, &action, nullptr);
  }
}

TemporaryPath::TemporaryPath(const std::string& path, bool is_folder) {
  if (path.size() >= kPathBytes) {
    throw std::length_error("temporary path longer than " + std::to_string(kPathBytes - 1) +
                            " bytes");
  }
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!g_slots[i].state.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].state.store(is_folder ? kFolder : kFile);
    slot_ = i;
    return;
  }
  throw std::length_error("more than " + std::to_string(kSlots) + " temporary outputs at once");
}

TemporaryPath::~TemporaryPath() { Release(); }

void TemporaryPath::Release() {
  if (slot_ >= 0) g_slots[slot_].state.store(kFree);
  slot_ = -1;
}

SignalWatch::SignalWatch() {
  if (g_watchers.load() == 0) {
    g_signal.store(0);
    g_cancelled.store(false);
  }
  g_watchers.fetch_add(1);
}
SignalWatch::~SignalWatch() { g_watchers.fetch_sub(1); }
int SignalWatch::signal() const { return g_signal.load(); }
const std::atomic<bool>* SignalWatch::cancelled() const { return &g_cancelled; }

int CaughtSignal() { return g_signal.load(); }
const std::atomic<bool>* SignalCancelFlag() { return &g_cancelled; }

bool InjectedFault(const char* kind) {
  static const char* spec = std::getenv("THRUSTSPACE_INJECT_FAULT");
  if (spec == nullptr) return false;
  const std::size_t length = std::strlen(kind);
  if (std::strncmp(spec, kind, length) != 0 || spec[length] != ':') return false;
  static std::atomic<long> count{0};
  const long wanted = std::strtol(spec + length + 1, nullptr, 10);
  return ++count == wanted;
}

std::string SpecialFileType(const std::string& path, bool follow) {
  struct stat info {};
  if ((follow ? ::stat(path.c_str(), &info) : ::lstat(path.c_str(), &info)) != 0) return "";
  if (S_ISREG(info.st_mode)) return "";
  if (S_ISDIR(info.st_mode)) return "a folder";
  if (S_ISCHR(info.st_mode)) return "a character device";
  if (S_ISBLK(info.st_mode)) return "a block device";
  if (S_ISFIFO(info.st_mode)) return "a FIFO";
  if (S_ISSOCK(info.st_mode)) return "a socket";
  if (S_ISLNK(info.st_mode)) return "a symbolic link";
  return "a special file";
}

}  // namespace thrustspace::cli
