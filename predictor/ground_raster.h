// A Cartesian raster of the egocentric ground plane, laid out like a map
// ahead of the wearer: column 0 is the far left (+x, since x points to the
// wearer's left), row 0 is the far end (z = z_max). Used for phi~ pictures,
// psi and the corpus's ground labels.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace futureloc::predictor {

struct GroundRaster {
  double cell = 0.2;       // metres
  double x_extent = 10.0;  // x from -x_extent to +x_extent
  double z_min = 0.0;
  double z_max = 20.0;

  int columns() const { return static_cast<int>(std::ceil(2.0 * x_extent / cell - 1e-9)); }
  int rows() const { return static_cast<int>(std::ceil((z_max - z_min) / cell - 1e-9)); }
  Eigen::Vector2d CellCentre(int column, int row) const {
    return {x_extent - (column + 0.5) * cell, z_max - (row + 0.5) * cell};
  }
  // false when (x, z) lies outside the raster.
  bool CellOf(double x, double z, int* column, int* row) const {
    const double c = (x_extent - x) / cell, r = (z_max - z) / cell;
    if (!(c >= 0.0 && r >= 0.0)) return false;
    *column = static_cast<int>(c);
    *row = static_cast<int>(r);
    return *column < columns() && *row < rows();
  }
  bool Valid() const {
    return std::isfinite(cell) && std::isfinite(x_extent) && std::isfinite(z_min) && std::isfinite(z_max) &&
           cell > 0.0 && x_extent > 0.0 && z_max > z_min && columns() <= 20000 && rows() <= 20000;
  }
  bool operator==(const GroundRaster&) const = default;
};

}  // namespace futureloc::predictor
