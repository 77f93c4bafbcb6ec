#include "eval/analyses.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/color_map.h"
#include "core/error.h"
#include "core/image_io.h"
#include "predictor/depth_input.h"
#include "predictor/figures.h"
#include "predictor/ground_raster.h"

namespace futureloc::eval {
namespace fs = std::filesystem;

namespace {

Eigen::MatrixXd StackedFutures(const std::vector<const EvalFrame*>& frames, int points) {
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(frames.size()), 2 * points);
  for (size_t i = 0; i < frames.size(); ++i)
    for (int j = 0; j < points; ++j) rows.row(static_cast<Eigen::Index>(i)).segment<2>(2 * j) = frames[i]->truth[j];
  return rows;
}

int FirstReaching99(const predictor::ReconstructionCurve& curve) {
  for (size_t i = 0; i < curve.explained.size(); ++i)
    if (curve.explained[i] >= 0.99) return curve.components[i];
  return 0;
}

// A trajectory drawn into an image, coloured by time (blue at 0.5 s to red at 15 s).
void DrawPathByTime(ImageRgb8& image, const PinholeCamera& camera, const predictor::EgoFrame& frame,
                    const Trajectory2d& path) {
  std::vector<Eigen::Vector2d> pixels;
  std::vector<bool> valid;
  for (const Eigen::Vector2d& p : path) {
    const Eigen::Vector3d c = frame.CameraFromGround(p.x(), p.y());
    valid.push_back(c.z() > 0.2);
    pixels.push_back(c.z() > 0.2 ? camera.Project(c) : Eigen::Vector2d::Zero());
  }
  Image<float> ramp(1, 1);
  for (size_t i = 0; i + 1 < pixels.size(); ++i) {
    if (!valid[i] || !valid[i + 1]) continue;
    const double t = static_cast<double>(i) / static_cast<double>(std::max<size_t>(1, pixels.size() - 2));
    ramp.at(0, 0) = static_cast<float>(t);
    const Image<uint8_t> colour = ColorizeScalar(ramp, 0.0f, 1.0f);
    const int steps = static_cast<int>((pixels[i + 1] - pixels[i]).norm()) + 1;
    if (steps > 5000) continue;
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector2d q = pixels[i] + (pixels[i + 1] - pixels[i]) * (static_cast<double>(s) / steps);
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int x = static_cast<int>(std::lround(q.x())) + dx, y = static_cast<int>(std::lround(q.y())) + dy;
          if (x < 0 || y < 0 || x >= image.width() || y >= image.height()) continue;
          for (int ch = 0; ch < 3; ++ch) image.at(x, y, ch) = colour.at(0, 0, ch);
        }
    }
  }
}

}  // namespace

BasisAnalysis AnalyseBases(const std::vector<const EvalFrame*>& train, const std::vector<const EvalFrame*>& test,
                           int points) {
  BasisAnalysis a;
  const Eigen::MatrixXd train_paths = StackedFutures(train, points), test_paths = StackedFutures(test, points);
  const int max_k = std::min<int>(12, static_cast<int>(train.size()) - 1);
  if (max_k < 2) return a;
  a.pca = predictor::MeasureReconstruction(train_paths, test_paths, predictor::BasisKind::kPca, max_k);
  a.dct = predictor::MeasureReconstruction(train_paths, test_paths, predictor::BasisKind::kDct, max_k);
  a.pca_components_99 = FirstReaching99(a.pca);
  a.dct_components_99 = FirstReaching99(a.dct);
  return a;
}

GazeAnalysis AnalyseGaze(const std::vector<EvalFrame>& frames) {
  GazeAnalysis g;
  g.histograms.assign(3, std::vector<double>(36, 0.0));
  g.pitch_histograms.assign(3, std::vector<double>(30, 0.0));
  g.counts.assign(3, 0);
  for (const EvalFrame& f : frames) {
    if (static_cast<int>(f.truth.size()) < 20) continue;
    const Eigen::Vector2d ahead = f.truth[19];  // t = 10 s
    if (ahead.norm() < 1.0) continue;           // standing still: no direction
    const double angle = std::atan2(ahead.x(), ahead.y()) * 180.0 / M_PI;  // > 0: to the left of the gaze
    const int bin = std::clamp(f.record.wearer ? f.record.wearer->pitch_bin : 0, 0, 2);
    const int cell = std::clamp(static_cast<int>(std::floor((angle + 90.0) / 5.0)), 0, 35);
    g.histograms[bin][cell] += 1.0;
    if (f.record.wearer) {
      const double below_eye = std::atan2(f.record.wearer->eye_height_m, ahead.norm()) * 180.0 / M_PI;
      const double against_gaze = below_eye - f.record.wearer->gaze_pitch_deg;
      g.pitch_histograms[bin][static_cast<size_t>(std::clamp(static_cast<int>(std::floor((against_gaze + 30.0) / 2.0)), 0, 29))] += 1.0;
    }
    ++g.counts[bin];
  }
  for (int b = 0; b < 3; ++b) {
    for (double& v : g.histograms[b]) v = g.counts[b] ? v / static_cast<double>(g.counts[b]) : 0.0;
    for (double& v : g.pitch_histograms[b]) v = g.counts[b] ? v / static_cast<double>(g.counts[b]) : 0.0;
  }
  return g;
}

Panel MakePanel(const fs::path& corpus, const EvalFrame& f, const View& v, const predictor::Prediction& p) {
  const predictor::FrameRecord& r = f.record;
  const predictor::GroundRaster figure_raster{0.1, 12.0, 0.0, 20.0};
  Panel panel;
  panel.name = fmt::format("{} frame {}", r.unit.value_or(""), r.number.value_or(0));
  const ImageRgb8 left = ReadPngRgb8(corpus / r.left);
  panel.image_with_truth = left;
  DrawPathByTime(panel.image_with_truth, r.intrinsics, f.true_frame, f.truth);
  panel.depth = ColorizeDepth(
      v.depth.empty() ? predictor::LoadDepth(corpus / r.depth_exact, r.intrinsics, predictor::DepthInputOptions()) : v.depth,
      20.0f);
  std::vector<predictor::Trajectory2d> paths;
  for (const predictor::PredictedTrajectory& t : p.trajectories) paths.push_back(t.points);
  const Trajectory2d truth_in_estimate = predictor::TransferTrajectory(f.truth, f.true_frame, v.frame);
  panel.egospace = predictor::DrawEgoSpaceFigure(v.map, figure_raster, 3, paths, &truth_in_estimate);
  const ImageRgb8 calm = predictor::Desaturate(left);
  panel.trajectories = predictor::DrawTrajectoriesOnImage(calm, r.intrinsics, v.frame, paths, &truth_in_estimate);
  panel.psi = predictor::DrawPsiOverImage(calm, predictor::ReprojectToImage(p.occluded, r.intrinsics, v.frame), 1.0f);
  return panel;
}

}  // namespace futureloc::eval
