#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace thrustspace::cli {

// Whether progress reaches stderr: kAuto shows it only when stderr is a terminal, so a log that
// captures stderr gets no '\r' noise; --progress forces it on, --quiet off (cli/main.cpp).
enum class ProgressMode { kAuto, kOn, kOff };
void SetProgressMode(ProgressMode mode);
bool ProgressShown();

// A step of a longer command ("report: audit of the failure subsets") on stderr, under the same
// rule as the progress bars.
void ProgressStep(const std::string& command, const std::string& what);

// A progress bar on stderr with rate and ETA, once the work has taken more than a second.
// `label` names the work ("audit", "policies"); `unit`, when given, names what done/total count.
class Progress {
 public:
  explicit Progress(std::string label, std::string unit = "")
      : label_(std::move(label)),
        unit_(std::move(unit)),
        start_(std::chrono::steady_clock::now()),
        enabled_(ProgressShown()) {}
  void Update(uint64_t done, uint64_t total) {
    if (!enabled_) return;
    const double elapsed = Seconds();
    // Quiet for the first second; then a few updates a second, and the last one.
    if (elapsed < 1.0 || (done < total && elapsed - last_ < 0.5)) return;
    last_ = elapsed;
    shown_ = true;
    const double fraction =
        static_cast<double>(done) / static_cast<double>(std::max<uint64_t>(total, 1));
    const double eta = done > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    const int width = 30;
    const int filled = std::clamp(static_cast<int>(width * fraction), 0, width);
    std::string counts;
    if (!unit_.empty()) {
      counts = " " + std::to_string(done) + "/" + std::to_string(total) + " " + unit_;
    }
    std::fprintf(stderr, "\r%s [%s%s] %5.1f%%%s, ETA %.0f s ", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                 100.0 * fraction, counts.c_str(), eta);
    std::fflush(stderr);
  }
  void Finish() {
    if (shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string label_;
  std::string unit_;
  std::chrono::steady_clock::time_point start_;
  bool enabled_;
  double last_ = 0.0;
  bool shown_ = false;
};

}  // namespace thrustspace::cli
