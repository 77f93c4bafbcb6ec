// The methods evaluated, in the order of the paper's tables. A new method is
// a new file in this folder and one line here.
#include <algorithm>

#include "eval/methods/depth_retrieval.h"
#include "eval/methods/methods.h"

namespace futureloc::eval {

std::vector<std::unique_ptr<Method>> MakeMethods() {
  // The two 2D baselines retrieve the same neighbours: one index for both.
  const auto depth_retrieval = std::make_shared<DepthRetrieval>();
  std::vector<std::unique_ptr<Method>> methods;
  methods.push_back(MakeGoingStraight());
  methods.push_back(MakePure2d(depth_retrieval));
  methods.push_back(MakeGroundPlane2d(depth_retrieval));
  methods.push_back(MakeEgoSpace(/*optimize=*/false));
  methods.push_back(MakeEgoSpace(/*optimize=*/true));
  methods.push_back(MakeEgoSpaceProximity());  // a variant that keeps the retrieved timing
  methods.push_back(MakeEgoSpaceNms());        // a variant that spends the first slots on distinct routes
  methods.push_back(MakeEgoSpace(/*optimize=*/true, /*mixed=*/true));  // ablation: one model for both environments
  return methods;
}

const std::vector<std::string>& MethodNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& method : MakeMethods()) out.push_back(method->name());
    return out;
  }();
  return names;
}

std::string MethodTitle(const std::string& name) {
  for (const auto& method : MakeMethods())
    if (method->name() == name) return method->title();
  return name;
}

}  // namespace futureloc::eval
