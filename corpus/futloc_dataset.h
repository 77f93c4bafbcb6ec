// The paper's released dataset layout (corpus/futloc_layout.h) in and out:
// `futureloc import futloc DIR -o manifest.jsonl` turns such a dataset into
// frame records that `train` and `eval` read (predictor/frame_record.h;
// each names its scene, and split.json beside them keeps train/ and test/), and
// `futureloc corpus export --format futloc` writes a corpus (or any set of
// records with depth, a ground plane and camera-frame futures) in that
// layout. docs/futloc_layout.md says the mapping and its precision.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace futureloc::corpus {

// The rotation the public readers apply to traj_prediction.txt's points
// before projecting them with the calibration's K (the authors' rig: the
// left camera's rectifying rotation, about 2.7 degrees about its y axis).
// Points in that file are in the unrectified left camera; images and
// disparities are rectified.
Eigen::Matrix3d FutlocRigRectification();

struct FutlocImportOptions {
  double baseline_m = 0.10;     // when calib_fisheye.txt gives none (the paper's rig: 100 mm)
  double frame_rate_hz = 30.0;  // the rate of the sequence's frames (the layout does not say; the paper's: 30)
  bool rig_rectification =
      true;                    // rotate the trajectories by FutlocRigRectification(); false: they are rectified already
  bool undistort_fov = false;  // the disparities are in the FOV-distorted image: resample them into the pinhole
  // The record's scene (what `eval` splits and groups by): every sequence is
  // `environment` ("indoor" or "outdoor") but those named in
  // outdoor_sequences ("<sequence>" or "<split>/<sequence>"), which are outdoor.
  std::string environment = "indoor";
  std::vector<std::string> outdoor_sequences;
  void Check() const;  // throws InputError("--<option>: ...")
};

// One imported sequence: the scene its records name (family "futloc", file
// "<split>/<sequence>", also their unit) and the layout's side of it.
struct FutlocImportedSequence {
  std::string split;  // "train", "test" or "" (DIR is one sequence)
  std::string scene;  // "<split>/<sequence>"
  bool indoor = true;
  size_t records = 0;
};

struct FutlocImportReport {
  size_t sequences = 0;
  size_t frames = 0;        // frame lines in the trajectory files
  size_t records = 0;       // written to the manifest
  size_t no_future = 0;     // frames with N = 0
  size_t no_disparity = 0;  // frames whose disparity file is missing
  size_t short_future = 0;  // records whose future covers less than the 15 s horizon
  size_t without_up = 0;    // records whose up vector is zero (the plane is left to RANSAC)
  std::vector<FutlocImportedSequence> imported;  // every sequence, in record order
};

// Reads DIR/train/<sequence>/ and DIR/test/<sequence>/ (or DIR itself when
// it is one sequence), gives every record its scene, writes each frame's depth as a 16-bit millimetre PNG
// under <manifest's directory>/futloc_depth/, then the manifest (last,
// atomically). Throws InputError naming the file and the problem.
FutlocImportReport ImportFutloc(const std::filesystem::path& dataset, const std::filesystem::path& manifest,
                                const FutlocImportOptions& options);

struct FutlocExportOptions {
  bool exact_depth = false;             // disparity from the exact depth instead of the record's (stereo) depth
  bool rig_rectification = true;        // write the trajectories unrectified, as the readers expect
  std::vector<std::string> test_units;  // units written under test/; every other unit goes under train/
};

struct FutlocExportReport {
  size_t sequences = 0, frames = 0;
  size_t bytes = 0;
};

// Reads every record of `corpus` (its manifest.jsonl, or its units'
// manifests) and writes OUT/train|test/<unit>/ in the layout. Needs depth,
// intrinsics, a baseline, the true ground plane and the camera-frame future
// of every record (a corpus in full mode has them).
FutlocExportReport ExportFutloc(const std::filesystem::path& corpus, const std::filesystem::path& output,
                                const FutlocExportOptions& options);

}  // namespace futureloc::corpus
