#include "scenes/person.h"

#include "core/random.h"
#include "scenes/builder.h"

namespace futureloc::scenes {

std::vector<Mesh> PersonTemplate() {
  SceneBuilder builder("person", 0, Environment::kUnknown);
  // One placeholder material per slot; its seed remembers the slot.
  for (int slot = 0; slot < kNumPersonSlots; ++slot) {
    Material placeholder;
    placeholder.seed = static_cast<uint32_t>(slot);
    builder.AddMaterial(placeholder);
  }
  const auto slot = [](PersonSlot s) { return static_cast<uint32_t>(s); };
  using V = Eigen::Vector3f;
  auto body = builder.NewObject(PartLabel::kAgent, "person");
  // Local x is the person's left (the wearer frame's convention), +z forward.
  for (float side : {-1.0f, 1.0f}) {
    body.Box(slot(PersonSlot::kShoes), V(side * 0.1f, 0.0f, 0.04f), V(0.1f, 0.08f, 0.27f));
    body.Frustum(slot(PersonSlot::kPants), V(side * 0.1f, 0.08f, 0.0f), 0.065f, 0.085f, 0.8f, 10);
    body.Frustum(slot(PersonSlot::kShirt), V(side * 0.235f, 0.86f, 0.0f), 0.04f, 0.055f, 0.54f, 8);
    body.Ellipsoid(slot(PersonSlot::kSkin), V(side * 0.235f, 0.84f, 0.0f), V(0.045f, 0.07f, 0.035f), 8, 5);
  }
  body.Box(slot(PersonSlot::kPants), V(0.0f, 0.8f, 0.0f), V(0.36f, 0.16f, 0.22f));
  body.Box(slot(PersonSlot::kShirt), V(0.0f, 0.93f, 0.0f), V(0.4f, 0.5f, 0.24f));
  body.Ellipsoid(slot(PersonSlot::kShirt), V(0.0f, 1.38f, 0.0f), V(0.23f, 0.07f, 0.12f), 12, 5);
  body.Cylinder(slot(PersonSlot::kSkin), V(0.0f, 1.42f, 0.0f), 0.05f, 0.1f, 8);
  body.Ellipsoid(slot(PersonSlot::kSkin), V(0.0f, 1.6f, 0.01f), V(0.085f, 0.115f, 0.1f), 12, 8);
  body.Ellipsoid(slot(PersonSlot::kHair), V(0.0f, 1.65f, -0.015f), V(0.092f, 0.095f, 0.1f), 12, 7);
  Scene scene = std::move(builder).Finish();
  // Finish() renumbers materials by first use; restore the slot numbers.
  for (Mesh& mesh : scene.meshes) mesh.material = scene.materials[mesh.material].seed;
  return scene.meshes;
}

const std::vector<Material>& PersonPalette(PersonSlot slot) {
  using P = TexturePattern;
  static const std::vector<Material> palettes[kNumPersonSlots] = {
      {{"skin_1", P::kNoise, {0.93f, 0.76f, 0.64f}, {0.82f, 0.64f, 0.52f}, 0.04f, 11},
       {"skin_2", P::kNoise, {0.78f, 0.57f, 0.42f}, {0.66f, 0.46f, 0.33f}, 0.04f, 12},
       {"skin_3", P::kNoise, {0.55f, 0.38f, 0.26f}, {0.44f, 0.29f, 0.19f}, 0.04f, 13},
       {"skin_4", P::kNoise, {0.36f, 0.24f, 0.17f}, {0.27f, 0.17f, 0.12f}, 0.04f, 14}},
      {{"hair_1", P::kMetal, {0.12f, 0.09f, 0.07f}, {0.05f, 0.04f, 0.03f}, 0.02f, 21},
       {"hair_2", P::kMetal, {0.45f, 0.30f, 0.16f}, {0.30f, 0.19f, 0.09f}, 0.02f, 22},
       {"hair_3", P::kMetal, {0.85f, 0.72f, 0.45f}, {0.65f, 0.52f, 0.30f}, 0.02f, 23},
       {"hair_4", P::kMetal, {0.60f, 0.60f, 0.60f}, {0.42f, 0.42f, 0.42f}, 0.02f, 24}},
      {{"shirt_red", P::kCloth, {0.75f, 0.15f, 0.15f}, {0.55f, 0.10f, 0.10f}, 0.05f, 31},
       {"shirt_blue", P::kCloth, {0.18f, 0.32f, 0.70f}, {0.10f, 0.20f, 0.48f}, 0.05f, 32},
       {"shirt_white", P::kCloth, {0.92f, 0.92f, 0.90f}, {0.70f, 0.70f, 0.70f}, 0.05f, 33},
       {"shirt_green", P::kStripes, {0.20f, 0.55f, 0.30f}, {0.85f, 0.85f, 0.80f}, 0.08f, 34},
       {"shirt_yellow", P::kCloth, {0.90f, 0.78f, 0.20f}, {0.70f, 0.58f, 0.10f}, 0.05f, 35},
       {"shirt_black", P::kCloth, {0.15f, 0.15f, 0.17f}, {0.06f, 0.06f, 0.07f}, 0.05f, 36},
       {"shirt_check", P::kTiles, {0.70f, 0.25f, 0.25f}, {0.20f, 0.20f, 0.35f}, 0.06f, 37},
       {"shirt_grey", P::kFabric, {0.55f, 0.55f, 0.58f}, {0.35f, 0.35f, 0.38f}, 0.04f, 38}},
      {{"pants_denim", P::kFabric, {0.22f, 0.30f, 0.48f}, {0.14f, 0.20f, 0.34f}, 0.03f, 41},
       {"pants_black", P::kFabric, {0.12f, 0.12f, 0.13f}, {0.05f, 0.05f, 0.06f}, 0.03f, 42},
       {"pants_khaki", P::kFabric, {0.66f, 0.58f, 0.42f}, {0.48f, 0.42f, 0.29f}, 0.03f, 43},
       {"pants_grey", P::kFabric, {0.45f, 0.45f, 0.47f}, {0.28f, 0.28f, 0.30f}, 0.03f, 44}},
      {{"shoes_black", P::kMetal, {0.10f, 0.10f, 0.10f}, {0.04f, 0.04f, 0.04f}, 0.05f, 51},
       {"shoes_white", P::kNoise, {0.88f, 0.88f, 0.86f}, {0.65f, 0.65f, 0.63f}, 0.05f, 52},
       {"shoes_brown", P::kNoise, {0.40f, 0.25f, 0.14f}, {0.26f, 0.16f, 0.09f}, 0.05f, 53}},
  };
  return palettes[static_cast<size_t>(slot)];
}

uint32_t PersonPaletteIndex(PersonSlot slot, uint32_t appearance) {
  const auto n = static_cast<uint32_t>(PersonPalette(slot).size());
  return static_cast<uint32_t>(MixSeed(appearance, static_cast<uint64_t>(slot) + 1) % n);
}

}  // namespace futureloc::scenes
