// A person: the template mesh that render/ draws for pedestrians and that
// sim/ and eval/ describe as a capsule and a footprint.
//
// The template stands with its feet at the origin, faces +z and is
// kPersonTemplateHeight tall; it is scaled to each person's height. Its
// meshes use material *slots* (PersonSlot) that the renderer maps to a
// person's own clothes, skin and hair.
#pragma once

#include <vector>

#include "scenes/scene.h"

namespace futureloc::scenes {

enum class PersonSlot : uint32_t { kSkin = 0, kHair = 1, kShirt = 2, kPants = 3, kShoes = 4 };
inline constexpr int kNumPersonSlots = 5;
inline constexpr float kPersonTemplateHeight = 1.75f;
// Half-width of the body at the shoulders (for footprints and capsules), m.
inline constexpr float kPersonShoulderHalfWidth = 0.25f;

// The template's meshes; Mesh::material holds a PersonSlot.
std::vector<Mesh> PersonTemplate();

// Materials for people: a palette per slot, and which entry a person with
// appearance `appearance` wears (deterministic, so the same person always
// looks the same).
const std::vector<Material>& PersonPalette(PersonSlot slot);
uint32_t PersonPaletteIndex(PersonSlot slot, uint32_t appearance);

}  // namespace futureloc::scenes
