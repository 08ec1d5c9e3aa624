#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace thrustspace::cli {

// A progress line on stderr with rate and ETA, once the work has taken more than a second.
class Progress {
 public:
  explicit Progress(std::string unit = "subsets")
      : unit_(std::move(unit)), start_(std::chrono::steady_clock::now()) {}
  void Update(uint64_t done, uint64_t total) {
    const double elapsed = Seconds();
    // Quiet for the first second; then a few updates a second, and the last one.
    if (elapsed < 1.0 || (done < total && elapsed - last_ < 0.5)) return;
    last_ = elapsed;
    shown_ = true;
    const double rate = done / elapsed;
    const double eta = rate > 0 ? (total - done) / rate : 0.0;
    const int width = 30;
    const int filled = static_cast<int>(width * static_cast<double>(done) / std::max<uint64_t>(total, 1));
    std::fprintf(stderr, "\r[%s%s] %5.1f%% %llu/%llu %s, %.3g/s, ETA %.0f s ",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                 100.0 * done / std::max<uint64_t>(total, 1),
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                 unit_.c_str(), rate, eta);
    std::fflush(stderr);
  }
  void Finish() {
    if (shown_) std::fprintf(stderr, "\n");
  }
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string unit_;
  std::chrono::steady_clock::time_point start_;
  double last_ = 0.0;
  bool shown_ = false;
};

}  // namespace thrustspace::cli
