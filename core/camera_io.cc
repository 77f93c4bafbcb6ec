#include "core/camera_io.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace futureloc {

nlohmann::json IntrinsicsToJson(const PinholeCamera& c) {
  return {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}};
}

PinholeCamera IntrinsicsFromJson(const nlohmann::json& json, const std::string& source) {
  if (!json.is_object())
    throw InputError(source, "intrinsics must be a JSON object with width, height, fx, fy, cx, cy");
  const auto number = [&](const char* key) {
    if (!json.contains(key)) throw InputError(source, fmt::format("intrinsics: missing '{}'", key));
    if (!json[key].is_number()) throw InputError(source, fmt::format("intrinsics: '{}' is not a number", key));
    return json[key].get<double>();
  };
  const auto integer = [&](const char* key) {
    const double v = number(key);
    if (v != std::floor(v) || std::abs(v) > 1e9)
      throw InputError(source, fmt::format("intrinsics: '{}' must be an integer", key));
    return static_cast<int>(v);
  };
  PinholeCamera camera;
  camera.width = integer("width");
  camera.height = integer("height");
  camera.fx = number("fx");
  camera.fy = number("fy");
  camera.cx = number("cx");
  camera.cy = number("cy");
  camera.Check(source);
  return camera;
}

nlohmann::json RigidToJson(const Rigid3& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({t.matrix()(r, 0), t.matrix()(r, 1), t.matrix()(r, 2), t.matrix()(r, 3)});
  return rows;
}

Rigid3 RigidFromJson(const nlohmann::json& json, const std::string& source) {
  if (!json.is_array() || json.size() != 4) throw InputError(source, "a transform must be a 4x4 array of rows");
  Rigid3 t = Rigid3::Identity();
  for (int r = 0; r < 4; ++r) {
    if (!json[r].is_array() || json[r].size() != 4) throw InputError(source, "a transform must be a 4x4 array of rows");
    for (int c = 0; c < 4; ++c) {
      if (!json[r][c].is_number()) throw InputError(source, "a transform holds a value that is not a number");
      t.matrix()(r, c) = json[r][c].get<double>();
    }
  }
  if (!IsRigid(t, 1e-6) || t.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    throw InputError(source, "the transform is not rigid (rotation not orthonormal, or non-finite)");
  return t;
}

}  // namespace futureloc
