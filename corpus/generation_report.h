// What generating units reports: time per stage, frames and bytes per unit,
// the totals of a run and its shard summary (DIR/shards/*.json), and the
// one-line messages a worker process sends its parent.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace futureloc::corpus {

// Seconds per stage, summed over frames.
struct GenerationTimes {
  double scene = 0, simulate = 0, render = 0, stereo = 0, labels = 0, egospace = 0, write = 0;
  double futures = 0;  // the plausible futures (sim/plausible_futures.h)
  double total() const { return scene + simulate + render + stereo + labels + egospace + futures + write; }
  GenerationTimes& operator+=(const GenerationTimes& other);
  nlohmann::json ToJson() const;  // {"scene": s, ...} in pipeline order of keys (sorted by JSON)
  static GenerationTimes FromJson(const nlohmann::json& json);
};

struct UnitReport {
  size_t frames = 0;          // frames in the unit's manifest
  size_t reused_frames = 0;   // frames kept from an interrupted run
  size_t skipped_frames = 0;  // poses the renderer refused (camera inside geometry)
  uint64_t bytes = 0;         // bytes of the unit's files
  bool already_complete = false;
  // Frames whose stereo depth gave a doubtful ground plane, or none (the
  // record's ground_plane_stereo_status; docs/predictor.md).
  size_t doubtful_stereo_plane = 0, no_stereo_plane = 0;
  GenerationTimes times;
};

// A worker's messages on its stdout, one JSON object per line:
//   {"frame": true}                        a frame is done (progress)
//   {"unit": I, "report": {...}}           unit I is done
struct WorkerMessage {
  bool frame_done = false;
  size_t unit_index = 0;
  std::optional<UnitReport> report;  // set for "unit done"
};
std::string EncodeWorkerMessage(const WorkerMessage& message);  // one line with its newline
// Throws InternalError for anything else: the worker is this program.
WorkerMessage DecodeWorkerMessage(const std::string& line);

// The totals of a run over its units.
struct GenerationTotals {
  size_t units = 0, frames = 0, reused = 0, skipped = 0, complete_before = 0;
  size_t doubtful_stereo_plane = 0, no_stereo_plane = 0;
  uint64_t bytes = 0;
  GenerationTimes times;
  void Add(const UnitReport& report);
  size_t made() const { return frames - reused; }
};

// DIR/shards/shard-I-of-N.json: what a shard made, how fast, and where the time went.
// Counts a unit's stereo planes from its manifest text (one record per line)
// into `report`: the same whether its frames were made now, kept from an
// interrupted run, or the unit was complete before.
void CountStereoPlanes(const std::string& manifest, UnitReport* report);

struct ShardSummary {
  int shard = 0, num_shards = 1, workers = 1;
  GenerationTotals totals;
  double wall_s = 0.0;
  nlohmann::json ToJson() const;
};

}  // namespace futureloc::corpus
