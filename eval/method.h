// A method evaluated on a corpus: a test frame in, k ranked trajectories out
// (in the frame's true ego frame). The paper's five (its Section 6.1) each
// live in eval/methods/, behind this one interface; a new method is one new
// file there and one line in eval/methods/registry.cc.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "corpus/config.h"
#include "eval/frames.h"
#include "eval/scoring.h"
#include "eval/views.h"
#include "predictor/model.h"
#include "predictor/predictor.h"

namespace futureloc::eval {

// What every method may use: the corpus, the split's frames, each depth
// source's views of them, and per depth source one model per environment
// (indoor, outdoor: the paper trains and scores them apart) and one mixed
// model trained on both (an option, and the ablation row).
struct EvalContext {
  std::filesystem::path corpus;
  corpus::CorpusConfig config;
  bool images = false;  // a full corpus (images and depth), not features only
  int k_max = 100;
  int threads = 2;
  bool mixed_model = false;  // every method uses the mixed model and retrieves from both environments
  double proximity_weight = 0.0;  // the timing-keeping variant's weight (chosen on the validation scenes)
  double nms_radius_m = 0.0;      // the diversity row's suppression radius (chosen on the validation scenes)
  // The EgoSpace grid the views' maps are on and the models are trained
  // with (the default's, but for the grid sweep's candidates).
  predictor::EgoSpaceOptions egospace_grid;
  std::vector<std::string> sources;  // depth sources, the main one first
  std::string main_source;
  std::vector<const EvalFrame*> train, test;
  std::map<std::string, std::vector<const View*>> train_views, test_views;  // source -> per frame
  std::map<std::string, predictor::Model> models;  // ModelKey(source, category) -> model
  std::map<std::string, double> straight_speed;    // category -> median moving training speed, m/s

  // "indoor" / "outdoor", or "mixed" when the mixed model is in use.
  std::string CategoryOf(bool indoor) const;
  static std::string ModelKey(const std::string& source, const std::string& category) { return source + "/" + category; }
  // The model a test frame of this environment is predicted with.
  const predictor::Model& ModelFor(const std::string& source, bool indoor) const;
  const predictor::Model& ModelOf(const std::string& source, const std::string& category) const;
  const View& TestView(const std::string& source, size_t i) const { return *test_views.at(source)[i]; }
  const View& TrainView(const std::string& source, size_t i) const { return *train_views.at(source)[i]; }
};

// One test frame's answer, and for the EgoSpace methods the prediction it
// came from (psi, for occluded space discovery and the panels).
struct MethodResult {
  MethodOutput output;
  std::unique_ptr<predictor::Prediction> prediction;  // in the view's ego frame
};

class Method {
 public:
  virtual ~Method() = default;
  virtual std::string name() const = 0;   // "pure_2d": keys in tables and metrics
  virtual std::string title() const = 0;  // "Pure 2D": the paper's row name
  // Whether the method runs once per depth source (the depth ablation) or on
  // the main source only.
  virtual bool PerDepthSource() const { return false; }
  // An ablation row (after the paper's rows; not one of the headline's baselines).
  virtual bool Ablation() const { return false; }
  // Why it cannot run on this corpus ("" when it can).
  virtual std::string Unavailable(const EvalContext& context) const { return ""; }
  // Learns what it needs from the training frames, once, before any Predict.
  virtual void Prepare(const EvalContext& context) {}
  // The answer for test frame `test_index` through depth source `source`.
  // Called from several threads at once.
  virtual MethodResult Predict(const EvalContext& context, size_t test_index, const std::string& source,
                               bool want_prediction) const = 0;
  // A method whose answer is another method's, transformed: that method's
  // name ("" for none). The evaluation then derives it from that method's
  // output for the same frame instead of predicting twice; Predict must
  // give the same answer on its own.
  virtual std::string DerivedFrom() const { return ""; }
  virtual MethodOutput Derive(const EvalContext& context, MethodOutput base) const { return base; }
};

// The methods in the order of the paper's tables (eval/methods/registry.cc).
std::vector<std::unique_ptr<Method>> MakeMethods();
// Their names, in that order.
const std::vector<std::string>& MethodNames();
std::string MethodTitle(const std::string& name);

}  // namespace futureloc::eval
