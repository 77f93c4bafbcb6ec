// A top-down picture of a scene for people: label colours, walkable ground
// in its surface colour, points of interest, a scale bar and a legend.
// Image x is world +x (right), image y is world +z (down): a view from above,
// not mirrored.
#pragma once

#include <string>

#include "core/image.h"
#include "scenes/ground_grid.h"
#include "scenes/scene.h"

namespace futureloc::scenes {

struct OverheadStyle {
  bool draw_pois = true;
  std::string title;  // empty: family, seed and size
  int max_side_px = 4096;
  int min_side_px = 640;  // small scenes are drawn with several pixels per cell
};

// The map as an RGB image; one pixel per grid cell, scaled to stay within [min_side_px, max_side_px].
Image<uint8_t> RenderOverheadMap(const Scene& scene, const GroundGrid& grid, const OverheadStyle& style = {});

// Colours used for part labels and point-of-interest kinds (RGB), shared with sim/ and eval/ pictures.
Eigen::Vector3i LabelColor(PartLabel label);
Eigen::Vector3i PoiColor(PoiKind kind);

// The map image's pixel for a world point, given the map's layout (for
// drawing paths on top). Returns false outside the map.
struct MapLayout {
  float x0 = 0, z0 = 0, metres_per_px = 0.1f;
  int stride = 1;                  // cells per pixel (large scenes)
  int pixels_per_cell = 1;         // pixels per cell (small scenes)
  int offset_x = 0, offset_y = 0;  // where the grid starts inside the image
  int width = 0, height = 0;       // of the grid part
};
MapLayout OverheadLayout(const GroundGrid& grid, const OverheadStyle& style = {});

}  // namespace futureloc::scenes
