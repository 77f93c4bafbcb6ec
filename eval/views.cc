#include "eval/views.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/npy.h"
#include "predictor/depth_input.h"
#include "predictor/ground_plane.h"
#include "predictor/stereo.h"

namespace futureloc::eval {
namespace fs = std::filesystem;

namespace {

predictor::EgoSpaceMap LoadMap(const fs::path& path) {
  const Image<float> image = NpyToFloatImage(ReadNpy(path, size_t{1} << 20), path.string());
  return predictor::EgoSpaceMap(predictor::EgoSpaceOptions(), std::vector<float>(image.data(), image.data() + image.size()));
}

DisparityErrors CompareDisparity(const DepthImage& estimated, const DepthImage& exact, double fx, double baseline_m) {
  DisparityErrors e;
  if (estimated.width() != exact.width() || estimated.height() != exact.height()) return e;
  for (int y = 0; y < exact.height(); ++y)
    for (int x = 0; x < exact.width(); ++x) {
      const float z = exact.at(x, y);
      if (!(z > 0.0f) || !std::isfinite(z)) continue;
      e.exact_pixels += 1.0;
      const float zs = estimated.at(x, y);
      if (!(zs > 0.0f) || !std::isfinite(zs)) continue;
      e.estimated += 1.0;
      const double error = std::abs(fx * baseline_m / zs - fx * baseline_m / z);
      e.bad1 += error > 1.0;
      e.bad2 += error > 2.0;
    }
  return e;
}

// A stored depth PNG in metres, 0 where it holds none. Not through
// predictor::LoadDepth, which refuses an image without any valid pixel: an
// exact depth of the sky, or a matcher that found nothing, is a fact here.
DepthImage StoredDepth(const fs::path& path, double scale) {
  const Image<uint16_t> stored = DecodePngGray16(ReadFileBytes(path, 1u << 28), path.string());
  DepthImage depth(stored.width(), stored.height(), 1, 0.0f);
  for (int y = 0; y < stored.height(); ++y)
    for (int x = 0; x < stored.width(); ++x) depth.at(x, y) = static_cast<float>(stored.at(x, y) * scale);
  return depth;
}

DepthImage ExactDepth(const fs::path& corpus, const predictor::FrameRecord& r) {
  return StoredDepth(corpus / r.depth_exact, r.DepthScale());
}

// A training set's frame: the map from the record's depth, read as `train`
// reads it (predictor/training_set.cc), in the frame's one plane.
View TrainingSetView(const EvalFrame& f, const std::string& source, const predictor::EgoSpaceOptions& grid,
                     bool keep_depth) {
  if (source != "stereo")
    throw Error("a training set has one depth source, stereo (the record's depth), not " + source);
  const predictor::FrameRecord& r = f.record;
  predictor::DepthInputOptions depth_options;
  depth_options.scale = r.DepthScale();
  DepthImage depth = predictor::LoadDepth(r.Resolve(r.depth), r.intrinsics, depth_options);
  View v;
  v.frame = f.true_frame;
  v.map = predictor::ComputeEgoSpace(depth, r.intrinsics, v.frame, grid);
  v.ok = true;
  v.doubtful_plane = f.fitted_plane == predictor::GroundPlaneStatus::kDoubtful;
  if (keep_depth) v.depth = std::move(depth);
  return v;
}

}  // namespace

std::vector<std::string> TrainingSetSources(const std::vector<std::string>& requested) {
  if (std::find(requested.begin(), requested.end(), "stereo") == requested.end())
    throw UsageError(
        "--depth-sources: a training set (no corpus.json) has one depth source, its records' depth, named stereo: "
        "give --depth-sources stereo");
  return {"stereo"};
}

void DisparityErrors::Add(const DisparityErrors& o) {
  exact_pixels += o.exact_pixels;
  estimated += o.estimated;
  bad1 += o.bad1;
  bad2 += o.bad2;
}

View ViewOf(const fs::path& corpus, const EvalFrame& f, const std::string& source, const corpus::CorpusConfig& config,
            bool keep_depth, bool compare_depth) {
  if (f.from_training_set) return TrainingSetView(f, source, predictor::EgoSpaceOptions(), keep_depth);
  const predictor::FrameRecord& r = f.record;
  View v;
  if (source == "exact") {
    v.frame = f.true_frame;
    v.map = LoadMap(corpus / r.egospace_exact);
    v.ok = true;
  } else if (source == "stereo") {
    if (!r.ground_plane_stereo || r.egospace_stereo.empty()) return v;
    v.frame = predictor::EgoFrame::FromGroundPlane(*r.ground_plane_stereo);
    v.map = LoadMap(corpus / r.egospace_stereo);
    v.ok = true;
    v.doubtful_plane = r.ground_plane_stereo_status == predictor::GroundPlaneStatus::kDoubtful;
    v.plane_status_known = r.ground_plane_stereo_status.has_value();
    if (keep_depth && !r.depth.empty())
      v.depth = predictor::LoadDepth(corpus / r.depth, r.intrinsics, predictor::DepthInputOptions());
    if (compare_depth && !r.depth.empty() && !r.depth_exact.empty())
      v.disparity = CompareDisparity(StoredDepth(corpus / r.depth, r.DepthScale()), ExactDepth(corpus, r), r.intrinsics.fx,
                                     r.baseline_m.value_or(config.baseline_m));
  } else {  // "dp": the paper's matcher on the stored pair
    const ImageRgb8 left = ReadPngRgb8(corpus / r.left);
    const ImageRgb8 right = ReadPngRgb8(corpus / r.right);
    predictor::StereoOptions stereo;
    stereo.matcher = predictor::StereoMatcher::kDp;
    stereo.dp.num_disparities = config.num_disparities;
    const DepthImage depth = predictor::DisparityToDepth(predictor::ComputeDisparity(left, right, stereo), r.intrinsics.fx,
                                                         r.baseline_m.value_or(config.baseline_m));
    predictor::GroundPlaneOptions ground;
    ground.seed = r.frame;
    if (compare_depth && !r.depth_exact.empty())
      v.disparity = CompareDisparity(depth, ExactDepth(corpus, r), r.intrinsics.fx, r.baseline_m.value_or(config.baseline_m));
    const predictor::GroundPlaneResult fit = predictor::FitGroundPlane(depth, r.intrinsics, ground);
    if (!fit.found()) return v;
    v.frame = predictor::EgoFrame::FromGroundPlane(fit.plane);
    v.map = predictor::ComputeEgoSpace(depth, r.intrinsics, v.frame);
    v.ok = true;
    v.doubtful_plane = fit.status == predictor::GroundPlaneStatus::kDoubtful;
  }
  return v;
}

View ViewOnGrid(const fs::path& corpus, const EvalFrame& f, const std::string& source,
                const predictor::EgoSpaceOptions& grid) {
  if (f.from_training_set) return TrainingSetView(f, source, grid, false);
  const predictor::FrameRecord& r = f.record;
  View v;
  if (source == "exact") {
    if (r.depth_exact.empty()) return v;
    v.frame = f.true_frame;
    v.map = predictor::ComputeEgoSpace(ExactDepth(corpus, r), r.intrinsics, v.frame, grid);
  } else if (source == "stereo") {
    if (!r.ground_plane_stereo || r.depth.empty()) return v;
    v.frame = predictor::EgoFrame::FromGroundPlane(*r.ground_plane_stereo);
    v.map = predictor::ComputeEgoSpace(StoredDepth(corpus / r.depth, r.DepthScale()), r.intrinsics, v.frame, grid);
    v.doubtful_plane = r.ground_plane_stereo_status == predictor::GroundPlaneStatus::kDoubtful;
  } else {
    throw UsageError("the grid sweep runs on the stereo or exact depth, not " + source);
  }
  v.ok = true;
  return v;
}

}  // namespace futureloc::eval
