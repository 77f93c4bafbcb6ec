// Furniture, street furniture, vegetation and vehicles at real-world sizes.
// Each Add* builds one object instance at ground point (x, z) with heading
// `yaw` (the object's local +z faces that heading) and returns its footprint
// for the Placer. `hs` scales heights (the family's height_scale option).
#pragma once

#include "core/random.h"
#include "scenes/builder.h"
#include "scenes/layout.h"

namespace futureloc::scenes {

struct PropMaterials {
  uint32_t wood = 0, dark_wood = 0, metal = 0, dark_metal = 0, concrete = 0, stone = 0;
  uint32_t bark = 0, foliage = 0, foliage_dark = 0, hedge = 0;
  uint32_t fabric[3] = {}, plastic[3] = {}, products[4] = {}, car_paint[5] = {}, tire = 0, glass = 0;
};
PropMaterials MakePropMaterials(MaterialPalette& palette);

struct PropContext {
  SceneBuilder& builder;
  const PropMaterials& m;
  Rng& rng;
  float hs = 1.0f;  // height scale
};

Footprint AddBench(PropContext& c, float x, float z, float yaw);
Footprint AddTable(PropContext& c, float x, float z, float yaw, float width, float depth, float height);
Footprint AddChair(PropContext& c, float x, float z, float yaw);
Footprint AddSofa(PropContext& c, float x, float z, float yaw);
Footprint AddArmchair(PropContext& c, float x, float z, float yaw);
Footprint AddBed(PropContext& c, float x, float z, float yaw);
Footprint AddWardrobe(PropContext& c, float x, float z, float yaw);
Footprint AddBookshelf(PropContext& c, float x, float z, float yaw);
Footprint AddFloorLamp(PropContext& c, float x, float z);
Footprint AddDesk(PropContext& c, float x, float z, float yaw);
Footprint AddCabinet(PropContext& c, float x, float z, float yaw);
Footprint AddLockers(PropContext& c, float x, float z, float yaw, float length);
// A shop gondola: a back panel with shelves of products on both sides.
Footprint AddShelfUnit(PropContext& c, float x, float z, float yaw, float length, float height, bool double_sided);
Footprint AddEndCap(PropContext& c, float x, float z, float yaw);
Footprint AddCheckout(PropContext& c, float x, float z, float yaw);
Footprint AddFreezer(PropContext& c, float x, float z, float yaw, float length, bool upright);
Footprint AddPalletStack(PropContext& c, float x, float z, float yaw);
Footprint AddDisplayTable(PropContext& c, float x, float z, float yaw);
Footprint AddClothesRack(PropContext& c, float x, float z, float yaw);
Footprint AddColumn(PropContext& c, float x, float z, float height, bool round);
Footprint AddPlanter(PropContext& c, float x, float z);
Footprint AddKiosk(PropContext& c, float x, float z, float yaw);
Footprint AddTree(PropContext& c, float x, float z);
Footprint AddBush(PropContext& c, float x, float z);
Footprint AddHedge(PropContext& c, float x, float z, float yaw, float length, float height);
Footprint AddLowWall(PropContext& c, float x, float z, float yaw, float length, float height);
Footprint AddLampPost(PropContext& c, float x, float z);
Footprint AddBollard(PropContext& c, float x, float z);
Footprint AddBin(PropContext& c, float x, float z);
Footprint AddSignPost(PropContext& c, float x, float z, float yaw);
Footprint AddBikeRack(PropContext& c, float x, float z, float yaw);
Footprint AddSculpture(PropContext& c, float x, float z);
// An advertising pillar (Litfass column), 1.8 to 2.6 m.
Footprint AddInfoPillar(PropContext& c, float x, float z);
enum class VehicleKind { kCar, kVan, kTruck, kBus };
Footprint AddVehicle(PropContext& c, float x, float z, float yaw, VehicleKind kind);
Footprint AddBusShelter(PropContext& c, float x, float z, float yaw);
Footprint AddVendingMachine(PropContext& c, float x, float z, float yaw);
Footprint AddPavilion(PropContext& c, float x, float z, float size);
Footprint AddPlayFrame(PropContext& c, float x, float z, float yaw);
// A building block with its base at ground level; returns its footprint.
Footprint AddBuilding(PropContext& c, uint32_t facade, float x, float z, float yaw, float width, float depth,
                      float height);

}  // namespace futureloc::scenes
