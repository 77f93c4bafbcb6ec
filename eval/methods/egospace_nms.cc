// "EgoSpace w/ opt. + NMS": the paper conjectures that diverse predictions
// raise precision at small k. EgoSpace w/ opt.'s ranked trajectories are
// reordered by greedy non-maximum suppression in trajectory space
// (eval/multi_future.h): near-duplicates of a better-ranked trajectory move
// behind the distinct ones, so the first few slots go to different routes.
// Nothing is dropped: the list keeps its length and precision at the largest
// k is that of EgoSpace w/ opt. The radius is chosen on the validation
// scenes (EvalContext::nms_radius_m; docs/evaluation.md).
#include "eval/methods/methods.h"
#include "eval/multi_future.h"

namespace futureloc::eval {

void ReorderByNonMaximumSuppression(MethodOutput& output, double radius_m) {
  const std::vector<size_t> order = NonMaximumSuppressionOrder(output.paths, radius_m);
  std::vector<Trajectory2d> paths;
  for (const size_t i : order) paths.push_back(std::move(output.paths[i]));
  output.paths = std::move(paths);
  if (output.changes.size() == order.size()) {
    std::vector<OptimisationChange> changes;
    for (const size_t i : order) changes.push_back(output.changes[i]);
    output.changes = std::move(changes);
  }
}

namespace {

class EgoSpaceNmsMethod final : public Method {
 public:
  EgoSpaceNmsMethod() : ranking_(MakeEgoSpace(/*optimize=*/true)) {}
  std::string name() const override { return "egospace_nms"; }
  std::string title() const override { return "EgoSpace w/ opt. + NMS"; }
  bool Ablation() const override { return true; }
  std::string Unavailable(const EvalContext& context) const override { return ranking_->Unavailable(context); }
  void Prepare(const EvalContext& context) override { ranking_->Prepare(context); }
  MethodResult Predict(const EvalContext& context, size_t i, const std::string& source, bool) const override {
    MethodResult result;
    result.output = Derive(context, ranking_->Predict(context, i, source, false).output);
    return result;
  }
  std::string DerivedFrom() const override { return ranking_->name(); }
  MethodOutput Derive(const EvalContext& context, MethodOutput base) const override {
    ReorderByNonMaximumSuppression(base, context.nms_radius_m);
    // The same trajectories as EgoSpace w/ opt.'s, whose optimisation the
    // report already examines.
    base.changes.clear();
    return base;
  }

 private:
  std::unique_ptr<Method> ranking_;
};

}  // namespace

std::unique_ptr<Method> MakeEgoSpaceNms() { return std::make_unique<EgoSpaceNmsMethod>(); }

}  // namespace futureloc::eval
