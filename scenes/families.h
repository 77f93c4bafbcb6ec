// The procedural scene families and their options.
//
// A scene is fully determined by (family, seed, options): the same triple
// gives the same scene, and the same .glb bytes.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "scenes/layout.h"
#include "scenes/scene.h"

namespace futureloc::scenes {

struct ParamSpec {
  std::string name;
  double default_value = 0.0;
  double min_value = 0.0;
  double max_value = 0.0;
  bool integer = false;
  std::string description;
};

using FamilyOptions = std::map<std::string, double, std::less<>>;

// Options resolved against a family's specs: every declared parameter has a value.
class FamilyParams {
 public:
  double Get(std::string_view name) const;
  int GetInt(std::string_view name) const;
  float GetF(std::string_view name) const { return static_cast<float>(Get(name)); }
  CommonParams Common() const;
  const FamilyOptions& values() const { return values_; }

 private:
  friend FamilyParams ResolveParams(const struct FamilyInfo&, const FamilyOptions&);
  FamilyOptions values_;
};

using Generator = std::function<Scene(uint64_t seed, const FamilyParams& params)>;

struct FamilyInfo {
  std::string name;
  Environment environment = Environment::kUnknown;
  std::string description;
  std::vector<ParamSpec> params;  // the family's own; the common ones are added by Families()
  Generator generate;
};

// Parameters every family takes (see CommonParams).
const std::vector<ParamSpec>& CommonParamSpecs();

// All families, indoor first, in a fixed order.
const std::vector<FamilyInfo>& Families();
// nullptr when there is no family of that name.
const FamilyInfo* FindFamily(std::string_view name);

// Checks options against the family's specs: unknown names, non-finite
// values, values out of range and non-integers for integer parameters throw
// InputError naming the family and the option.
FamilyParams ResolveParams(const FamilyInfo& family, const FamilyOptions& options);

// Parses "name=value" (the --set syntax). Throws InputError.
std::pair<std::string, double> ParseOptionAssignment(std::string_view text);

// Makes a scene; throws InputError for an unknown family or bad options.
Scene MakeScene(std::string_view family, uint64_t seed, const FamilyOptions& options = {});

// The generators (one per file under scenes/families/).
Scene GenerateMall(uint64_t seed, const FamilyParams& params);
Scene GenerateGrocery(uint64_t seed, const FamilyParams& params);
Scene GenerateShowroom(uint64_t seed, const FamilyParams& params);
Scene GenerateOffice(uint64_t seed, const FamilyParams& params);
Scene GenerateCampus(uint64_t seed, const FamilyParams& params);
Scene GeneratePark(uint64_t seed, const FamilyParams& params);
Scene GenerateStreet(uint64_t seed, const FamilyParams& params);
Scene GenerateBusStop(uint64_t seed, const FamilyParams& params);

}  // namespace futureloc::scenes
