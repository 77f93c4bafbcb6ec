// Camera intrinsics and poses as JSON: {"width", "height", "fx", "fy", "cx", "cy"}
// and 4x4 row-major matrices. Readers of other formats (OpenCV calibration
// YAML) live where OpenCV is (predictor/).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "core/camera.h"
#include "core/geometry.h"

namespace futureloc {

nlohmann::json IntrinsicsToJson(const PinholeCamera& camera);
// Throws InputError("<source>: ...") for missing keys, wrong types or impossible values.
PinholeCamera IntrinsicsFromJson(const nlohmann::json& json, const std::string& source);

nlohmann::json RigidToJson(const Rigid3& transform);  // 4x4 row-major
Rigid3 RigidFromJson(const nlohmann::json& json, const std::string& source);

}  // namespace futureloc
