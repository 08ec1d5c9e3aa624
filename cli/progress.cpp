#include "cli/progress.h"

#include <unistd.h>

#include <atomic>
#include <iostream>

namespace thrustspace::cli {
namespace {

std::atomic<ProgressMode> g_mode{ProgressMode::kAuto};

}  // namespace

void SetProgressMode(ProgressMode mode) { g_mode.store(mode); }

bool ProgressShown() {
  switch (g_mode.load()) {
    case ProgressMode::kOn:
      return true;
    case ProgressMode::kOff:
      return false;
    case ProgressMode::kAuto:
      break;
  }
  return ::isatty(STDERR_FILENO) == 1;
}

void ProgressStep(const std::string& command, const std::string& what) {
  if (ProgressShown()) std::cerr << command << ": " << what << "\n";
}

}  // namespace thrustspace::cli
