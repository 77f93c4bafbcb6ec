#include "scenes/overhead_map.h"

#include <gtest/gtest.h>

#include "core/image_io.h"
#include "scenes/families.h"
#include "tests/test_utility/synthetic_scenes.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::scenes {
namespace {

TEST(OverheadMap, ColoursMatchWhatIsThere) {
  auto builder = testing::FlatGroundBuilder(10.0f);
  testing::AddBoxObject(builder, PartLabel::kWall, {-5, 0, 0}, {2, 3, 2});
  testing::AddBoxObject(builder, PartLabel::kProp, {5, 0, 0}, {2, 0.8f, 2});
  builder.AddPoi(PoiKind::kExit, 0, 8);
  const Scene scene = std::move(builder).Finish();
  const GroundGrid grid = RasterizeGround(scene);
  const Image<uint8_t> image = RenderOverheadMap(scene, grid);
  const MapLayout layout = OverheadLayout(grid);
  ASSERT_EQ(image.channels(), 3);
  ASSERT_GE(image.width(), layout.width);
  const auto pixel = [&](float x, float z) {
    const int px = layout.offset_x + static_cast<int>((x - layout.x0) / layout.metres_per_px);
    const int py = layout.offset_y + static_cast<int>((z - layout.z0) / layout.metres_per_px);
    return Eigen::Vector3i(image.at(px, py, 0), image.at(px, py, 1), image.at(px, py, 2));
  };
  // The wall's colour is the label colour (shaded by height); the prop's is bluish; free ground is light.
  const Eigen::Vector3i wall = pixel(-5, 0), prop = pixel(5, 0), free = pixel(0, -5);
  const Eigen::Vector3i wall_label = LabelColor(PartLabel::kWall);
  EXPECT_NEAR(static_cast<double>(wall.x()) / wall.z(), static_cast<double>(wall_label.x()) / wall_label.z(), 0.05);
  EXPECT_GT(prop.z(), prop.x());
  EXPECT_GT(free.sum(), wall.sum() + 150);
  // The exit is drawn in its colour.
  EXPECT_EQ(pixel(0, 8), PoiColor(PoiKind::kExit));
}

TEST(OverheadMap, FamilyMapIsAPngWorthLookingAt) {
  const Scene scene = MakeScene("campus", 3);
  const Image<uint8_t> image = RenderOverheadMap(scene, RasterizeGround(scene));
  const auto path = testing::ScratchDir() / "map.png";
  WritePng(path, image);
  const Image<uint8_t> back = ReadPngRgb8(path);
  EXPECT_EQ(back, image);
  // Not blank: many distinct colours.
  std::set<uint32_t> colours;
  for (int y = 0; y < image.height(); y += 3)
    for (int x = 0; x < image.width(); x += 3)
      colours.insert(image.at(x, y, 0) << 16 | image.at(x, y, 1) << 8 | image.at(x, y, 2));
  EXPECT_GT(colours.size(), 20u);
  EXPECT_GE(image.width(), 600);
}

}  // namespace
}  // namespace futureloc::scenes
