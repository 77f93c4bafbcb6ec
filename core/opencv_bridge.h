// Zero-copy views between core::Image and cv::Mat. Include only from .cc files:
// OpenCV's headers are heavy.
#pragma once

#include <opencv2/core.hpp>

#include "core/image.h"

namespace futureloc {

template <typename T>
constexpr int CvDepthOf() {
  if constexpr (std::is_same_v<T, uint8_t>)
    return CV_8U;
  else if constexpr (std::is_same_v<T, uint16_t>)
    return CV_16U;
  else if constexpr (std::is_same_v<T, int16_t>)
    return CV_16S;
  else if constexpr (std::is_same_v<T, int32_t> || std::is_same_v<T, uint32_t>)
    return CV_32S;
  else if constexpr (std::is_same_v<T, float>)
    return CV_32F;
  else if constexpr (std::is_same_v<T, double>)
    return CV_64F;
}

template <typename T>
cv::Mat AsMat(Image<T>& image) {
  return cv::Mat(image.height(), image.width(), CV_MAKETYPE(CvDepthOf<T>(), image.channels()), image.data());
}
template <typename T>
const cv::Mat AsMat(const Image<T>& image) {
  return cv::Mat(image.height(), image.width(), CV_MAKETYPE(CvDepthOf<T>(), image.channels()),
                 const_cast<T*>(image.data()));
}
template <typename T>
Image<T> FromMat(const cv::Mat& mat) {
  FL_CHECK(mat.depth() == CvDepthOf<T>());
  Image<T> image(mat.cols, mat.rows, mat.channels());
  cv::Mat view = AsMat(image);
  mat.copyTo(view);
  return image;
}

}  // namespace futureloc
