#include "predictor/module_info.h"

#include <fmt/format.h>
#include <Eigen/Core>
#include <opencv2/core/version.hpp>

namespace futureloc::predictor {

std::string LibraryVersions() {
  return fmt::format("Eigen {}.{}.{}, OpenCV {}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION,
                     CV_VERSION);
}

}  // namespace futureloc::predictor
