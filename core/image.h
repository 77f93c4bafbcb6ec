// A plain image buffer, row-major and interleaved, that every module can use
// without pulling in OpenCV. core/opencv_bridge.h wraps it as a cv::Mat
// without copying.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/error.h"

namespace futureloc {

template <typename T>
class Image {
 public:
  using value_type = T;

  Image() = default;
  Image(int width, int height, int channels = 1, T fill = T())
      : width_(width),
        height_(height),
        channels_(channels),
        data_(static_cast<size_t>(width) * height * channels, fill) {
    FL_CHECK(width >= 0 && height >= 0 && channels > 0);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  bool empty() const { return data_.empty(); }
  size_t size() const { return data_.size(); }

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::vector<T>& values() { return data_; }
  const std::vector<T>& values() const { return data_; }

  T& at(int x, int y, int c = 0) { return data_[(static_cast<size_t>(y) * width_ + x) * channels_ + c]; }
  const T& at(int x, int y, int c = 0) const { return data_[(static_cast<size_t>(y) * width_ + x) * channels_ + c]; }
  T* row(int y) { return data_.data() + static_cast<size_t>(y) * width_ * channels_; }
  const T* row(int y) const { return data_.data() + static_cast<size_t>(y) * width_ * channels_; }

  void Fill(T value) { std::fill(data_.begin(), data_.end(), value); }

  bool operator==(const Image& other) const = default;

 private:
  int width_ = 0;
  int height_ = 0;
  int channels_ = 1;
  std::vector<T> data_;
};

using ImageRgb8 = Image<uint8_t>;   // 3 channels, R G B
using ImageGray8 = Image<uint8_t>;  // 1 channel
using DepthImage = Image<float>;    // metres along the optical axis
using LabelImage = Image<uint32_t>;

}  // namespace futureloc
