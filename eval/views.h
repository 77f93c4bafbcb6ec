// A frame seen through one depth source: its EgoSpace map and the ego frame
// the map is in. "exact": the corpus's map from exact depth, in the true
// plane. "stereo": the corpus's map from its stereo depth, in the plane
// RANSAC found on it. "dp": the paper's scan-line matcher run on the stored
// pair now, then RANSAC and the map (full corpora only). A training set's
// frame has one source, "stereo": the map computed now from the record's
// depth in the frame's true plane (EvalFrame::from_training_set).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "corpus/config.h"
#include "eval/frames.h"
#include "predictor/ego_frame.h"
#include "predictor/egospace.h"

namespace futureloc::eval {

inline const std::vector<std::string> kDepthSources = {"stereo", "exact", "dp"};

// An estimated depth against the exact one, in disparity (d = fx B / Z) over
// the pixels with exact depth: sums over frames, rates from them.
struct DisparityErrors {
  double exact_pixels = 0.0;      // pixels with exact depth
  double estimated = 0.0;         // ... that the estimate covers
  double bad1 = 0.0, bad2 = 0.0;  // ... off by more than 1 and 2 pixels
  void Add(const DisparityErrors& other);
  double Bad1() const { return estimated > 0.0 ? bad1 / estimated : 0.0; }
  double Bad2() const { return estimated > 0.0 ? bad2 / estimated : 0.0; }
  double Density() const { return exact_pixels > 0.0 ? estimated / exact_pixels : 0.0; }
};

struct View {
  bool ok = false;  // false: no ground plane was found on this source's depth
  // A plane was found but its fit is doubtful (docs/predictor.md): the frame
  // is still predicted and scored, and the report counts it.
  bool doubtful_plane = false;
  bool plane_status_known = true;  // false: a corpus written before the stereo fit's status was kept
  predictor::EgoFrame frame;
  predictor::EgoSpaceMap map;
  DepthImage depth;  // the stereo depth, when asked for (the panels)
  // Full corpora: the source's depth against the exact depth ("stereo", "dp").
  std::optional<DisparityErrors> disparity;
};

// The test frames' ground planes through one depth source: how many were
// doubtful, and how many had none (scored as misses by every method that
// needs the plane).
struct PlaneCounts {
  size_t frames = 0, doubtful = 0, none = 0, unknown = 0;  // unknown: found, but whether doubtful was not recorded
  void Add(const View& view) {
    ++frames;
    doubtful += view.ok && view.doubtful_plane;
    unknown += view.ok && !view.plane_status_known;
    none += !view.ok;
  }
};

// A training set's one depth source (ReadTrainingSetFrames): each record's
// depth, named "stereo" so that the tables and metrics keep their keys.
// Throws UsageError when `requested` (--depth-sources) leaves it out.
std::vector<std::string> TrainingSetSources(const std::vector<std::string>& requested);

// compare_depth: also the source's disparity errors against the exact depth
// (full corpora; stereo and dp).
View ViewOf(const std::filesystem::path& corpus, const EvalFrame& frame, const std::string& source,
            const corpus::CorpusConfig& config, bool keep_depth, bool compare_depth = false);

// The view's map computed again on another EgoSpace grid from the stored
// depth ("stereo": the stereo depth in its stored plane; "exact": the exact
// depth in the true plane). Full corpora and training sets (the grid sweep).
View ViewOnGrid(const std::filesystem::path& corpus, const EvalFrame& frame, const std::string& source,
                const predictor::EgoSpaceOptions& grid);

}  // namespace futureloc::eval
