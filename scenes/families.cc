#include "scenes/families.h"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace futureloc::scenes {

const std::vector<ParamSpec>& CommonParamSpecs() {
  static const std::vector<ParamSpec> specs = {
      {"density", 1.0, 0.0, 4.0, false, "multiplies the number of clutter objects (furniture, props, vegetation)"},
      {"height_scale", 1.0, 0.25, 3.0, false, "multiplies the height of obstacles and props (not walls or buildings)"},
      {"size", 1.0, 0.5, 2.0, false, "multiplies the extent of the layout"},
  };
  return specs;
}

const std::vector<FamilyInfo>& Families() {
  static const std::vector<FamilyInfo> families = [] {
    using E = Environment;
    std::vector<FamilyInfo> list = {
        {"mall",
         E::kIndoor,
         "shopping mall corridor with shopfronts, open shop doors, side corridors, columns and kiosks",
         {{"shops_per_side", 7, 2, 16, true, "shops along each side of the main corridor"},
          {"corridor_width", 9.0, 5.0, 16.0, false, "width of the main corridor, m"},
          {"shop_depth", 8.0, 5.0, 14.0, false, "depth of a shop, m"},
          {"side_corridors", 2, 0, 4, true, "side corridors branching off the main one"}},
         GenerateMall},
        {"grocery",
         E::kIndoor,
         "grocery store with shelf aisles, end caps, checkouts, fridges and pallets",
         {{"aisles", 8, 3, 16, true, "number of shelf rows"},
          {"aisle_length", 14.0, 6.0, 24.0, false, "length of a shelf block, m"},
          {"aisle_width", 2.2, 1.6, 3.5, false, "free width of an aisle, m"},
          {"shelf_height", 1.9, 1.2, 2.6, false, "height of the shelves, m (times height_scale)"}},
         GenerateGrocery},
        {"showroom",
         E::kIndoor,
         "furniture showroom: a winding path past room sets of irregular furniture behind partitions",
         {{"rows", 3, 2, 5, true, "rows of room sets (the path turns at the end of each)"},
          {"rooms_per_row", 4, 2, 8, true, "room sets along each side of a path segment"},
          {"path_width", 2.4, 1.5, 4.0, false, "width of the main path, m"}},
         GenerateShowroom},
        {"office",
         E::kIndoor,
         "school or office corridors with doorways into rooms, lockers and cross corridors",
         {{"rooms_per_side", 6, 2, 12, true, "rooms along each side of the main corridor"},
          {"corridor_width", 3.0, 2.0, 5.0, false, "width of the corridors, m"},
          {"room_depth", 7.0, 4.0, 10.0, false, "depth of a room, m"},
          {"cross_corridors", 1, 0, 3, true, "corridors crossing the main one"}},
         GenerateOffice},
        {"campus",
         E::kOutdoor,
         "campus plaza: buildings around paved paths and lawns, benches, trees, low walls",
         {{"buildings", 6, 3, 12, true, "buildings around the plaza"},
          {"trees", 30, 0, 120, true, "trees (times density)"},
          {"extent", 70.0, 40.0, 120.0, false, "side of the square site, m"}},
         GenerateCampus},
        {"park",
         E::kOutdoor,
         "park with lawns, winding paths, trees, bushes, lamp posts, benches and a pavilion",
         {{"trees", 60, 0, 200, true, "trees (times density)"},
          {"bushes", 45, 0, 200, true, "bushes (times density)"},
          {"extent", 80.0, 40.0, 140.0, false, "side of the square park, m"}},
         GeneratePark},
        {"street",
         E::kOutdoor,
         "downtown street: sidewalks, shop facades with alleys, parked cars, kiosks, poles and a cross street",
         {{"length", 90.0, 40.0, 160.0, false, "length of the street, m"},
          {"road_width", 8.0, 5.0, 14.0, false, "width of the road, m"},
          {"sidewalk_width", 4.5, 2.5, 8.0, false, "width of each sidewalk, m"},
          {"cars", 16, 0, 40, true, "parked vehicles (times density)"}},
         GenerateStreet},
        {"busstop",
         E::kOutdoor,
         "bus stop: shelter, vending machines, a parked bus and cars, a building front and a parking lot",
         {{"length", 60.0, 40.0, 120.0, false, "length of the street, m"},
          {"vehicles", 10, 0, 30, true, "parked cars besides the bus (times density)"},
          {"shelters", 1, 1, 3, true, "bus shelters"}},
         GenerateBusStop},
    };
    return list;
  }();
  return families;
}

const FamilyInfo* FindFamily(std::string_view name) {
  for (const FamilyInfo& family : Families())
    if (family.name == name) return &family;
  return nullptr;
}

double FamilyParams::Get(std::string_view name) const {
  const auto it = values_.find(name);
  FL_CHECK_MSG(it != values_.end(), std::string("undeclared family parameter ") + std::string(name));
  return it->second;
}

int FamilyParams::GetInt(std::string_view name) const { return static_cast<int>(std::lround(Get(name))); }

CommonParams FamilyParams::Common() const { return {GetF("density"), GetF("height_scale"), GetF("size")}; }

FamilyParams ResolveParams(const FamilyInfo& family, const FamilyOptions& options) {
  std::vector<ParamSpec> specs = family.params;
  specs.insert(specs.end(), CommonParamSpecs().begin(), CommonParamSpecs().end());
  FamilyParams params;
  for (const ParamSpec& spec : specs) params.values_[spec.name] = spec.default_value;
  const std::string source = "family '" + family.name + "'";
  for (const auto& [option_name, value] : options) {
    const std::string& name = option_name;  // a plain reference: clang 14 cannot capture structured bindings
    const auto spec = std::find_if(specs.begin(), specs.end(), [&](const ParamSpec& s) { return s.name == name; });
    if (spec == specs.end()) {
      std::string known;
      for (const ParamSpec& s : specs) known += (known.empty() ? "" : ", ") + s.name;
      throw InputError(source, fmt::format("unknown option '{}' (known: {})", name, known));
    }
    if (!std::isfinite(value)) throw InputError(source, fmt::format("option '{}' is not a finite number", name));
    if (value < spec->min_value || value > spec->max_value)
      throw InputError(source, fmt::format("option '{}' = {} is outside its range [{}, {}]", name, value,
                                           spec->min_value, spec->max_value));
    if (spec->integer && value != std::round(value))
      throw InputError(source, fmt::format("option '{}' = {} must be a whole number", name, value));
    params.values_[name] = value;
  }
  return params;
}

std::pair<std::string, double> ParseOptionAssignment(std::string_view text) {
  const size_t equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0)
    throw InputError(fmt::format("option '{}' is not of the form name=value", text));
  const std::string name(text.substr(0, equals));
  const std::string_view value_text = text.substr(equals + 1);
  double value = 0.0;
  const auto result = std::from_chars(value_text.data(), value_text.data() + value_text.size(), value);
  if (result.ec != std::errc() || result.ptr != value_text.data() + value_text.size())
    throw InputError(fmt::format("option '{}': '{}' is not a number", name, value_text));
  return {name, value};
}

Scene MakeScene(std::string_view family_name, uint64_t seed, const FamilyOptions& options) {
  const FamilyInfo* family = FindFamily(family_name);
  if (!family) {
    std::string known;
    for (const FamilyInfo& f : Families()) known += (known.empty() ? "" : ", ") + f.name;
    throw InputError(fmt::format("unknown scene family '{}' (known: {})", family_name, known));
  }
  Scene scene = family->generate(seed, ResolveParams(*family, options));
  ValidateScene(scene, "generated " + family->name + " scene");
  return scene;
}

}  // namespace futureloc::scenes
