// Corpus generation, verification, indexing and merging (docs/dataset.md).
//
//   DIR/corpus.json                 the config and the unit list (written first)
//   DIR/scenes/<family>-sNN.glb     each scene's mesh, once
//   DIR/episodes/<unit>/            one walker's episode:
//       episode.json                the simulated episode (sim/ format, 30 Hz)
//       NNNNNN.json                 a frame's record (written after its files)
//       NNNNNN_*.png / *.npy        the frame's images and arrays
//       manifest.jsonl              every frame's record with checksums, written last:
//                                   the unit is complete when it exists
//   DIR/shards/shard-I-of-N.json    a shard's summary, written when it finishes
//   DIR/manifest.jsonl              every frame of every unit (`corpus index`)
//
// Every file goes through AtomicWriteFile, so a reader or a resumed run
// never sees a partial file under a final name. Every unit depends only on
// the config and its own seeds, never on which shard or worker made it.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eval/corpus_config.h"

namespace futureloc::eval {

inline constexpr int kCorpusFormatVersion = 1;

// Seconds per stage, summed over frames.
struct GenerationTimes {
  double scene = 0, simulate = 0, render = 0, stereo = 0, labels = 0, egospace = 0, write = 0;
  double total() const { return scene + simulate + render + stereo + labels + egospace + write; }
  GenerationTimes& operator+=(const GenerationTimes& other);
};

struct UnitReport {
  size_t frames = 0;          // frames in the unit's manifest
  size_t reused_frames = 0;   // frames kept from an interrupted run
  size_t skipped_frames = 0;  // poses the renderer refused (camera inside geometry)
  uint64_t bytes = 0;         // bytes of the unit's files
  bool already_complete = false;
  GenerationTimes times;
};

// Thrown when the stop flag is raised between frames (SIGINT, SIGTERM).
struct GenerationInterrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};

// Creates DIR and its corpus.json, or checks that an existing one holds the
// same config (shards of one corpus share a directory); a directory with
// another corpus or other content is refused. Throws InputError or IoError.
void PrepareCorpusDirectory(const std::filesystem::path& root, const CorpusConfig& config);

// The units of `units` that already have files in DIR (complete or not).
std::vector<std::string> StartedUnits(const std::filesystem::path& root, const std::vector<CorpusUnit>& units);

// Reads DIR/corpus.json. Throws InputError.
CorpusConfig ReadCorpusDirectoryConfig(const std::filesystem::path& root);

// Generates units one after another, keeping the last scene, its Bullet
// world and walkable map, and the renderer between them.
class UnitGenerator {
 public:
  UnitGenerator(const CorpusConfig& config, std::filesystem::path root);
  ~UnitGenerator();
  // Writes the unit (or completes an interrupted one). `on_frame` is called
  // after every frame; `stop` is checked between frames.
  UnitReport Generate(const CorpusUnit& unit, const std::atomic<bool>* stop = nullptr,
                      const std::function<void()>& on_frame = {});

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Frames a unit will hold (before any the renderer refuses).
size_t PlannedFrames(const CorpusConfig& config);

struct VerifyReport {
  size_t units = 0, complete_units = 0, frames = 0, files = 0;
  uint64_t bytes = 0;
  std::vector<std::string> problems;  // "<file>: <problem>", one per bad file
  bool ok() const { return problems.empty(); }
};
// Checks completeness (every unit of the config has a manifest), every
// listed file's size and checksum, every record's consistency with its
// manifest line, stray temporaries, and the top-level manifest if present.
VerifyReport VerifyCorpus(const std::filesystem::path& root);

// Writes DIR/manifest.jsonl from the units' manifests, in unit order.
// Throws InputError naming the incomplete units when any is missing.
size_t IndexCorpus(const std::filesystem::path& root);

// Joins corpora made from the same config (shards in separate directories)
// into `output`: hard links where possible, copies otherwise; a unit present
// in several inputs must be byte-identical. Then indexes. Returns the units merged.
size_t MergeCorpora(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& output);

// Hex XXH3-64 of a file's bytes, as the manifests store it.
std::string FileChecksum(const std::filesystem::path& path);

}  // namespace futureloc::eval
