#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace thrustspace::render {

// A decoded RGB image, for checks against golden images.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // width x height x 3, rows top down
};

// Throws std::invalid_argument when the bytes are not a PNG cairo can read.
Image image_from_png(const std::string& bytes);

struct ImageDifference {
  bool same_size = false;
  double mean_abs = 0.0;       // mean |a - b| over all channels [0, 255]
  double fraction_over = 0.0;  // share of pixels with a channel differing by more than threshold
  int max_abs = 0;
};

ImageDifference image_difference(const Image& a, const Image& b, int threshold = 48);

}  // namespace thrustspace::render
