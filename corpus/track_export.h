// Every unit's pedestrian tracks, the wearer's and the crowd's, in the plain
// text format of the ETH/UCY benchmarks, so that trajectory-forecasting tools
// read a futureloc corpus unchanged (docs/dataset.md, "Pedestrian tracks").
//
// The variant is the one the Social GAN release (Gupta et al., CVPR 2018)
// distributes and most forecasting code since reads (Trajectron++, STGAT,
// Social-STGCNN...): one tab-separated line per person per time step,
// `frame  id  x  y`, sorted by frame then id; frames 10 apart at 2.5 Hz
// (0.4 s, the ETH/UCY annotation rate, numbered as 25 fps video frames
// subsampled by 10); x and y in metres on the ground plane.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace futureloc::corpus {

struct TrackExportOptions {
  double rate_hz = 2.5;  // the episodes' rate (30 Hz) must be a whole multiple of it
  int frame_step = 10;   // frame numbers per time step
  void Check() const;    // throws UsageError
};

struct TrackExportReport {
  size_t units = 0, people = 0, rows = 0;
  uint64_t bytes = 0;
};

// Writes OUT/<unit>.txt for every unit of the corpus at `corpus` (its
// episodes/<unit>/episode.json) and OUT/tracks.json, the legend: format,
// rate, columns, and per unit its file, the wearer's id (1) and the crowd's
// ids (2, 3, ... in the episode's order, with their instance ids in the
// labels). Every episode is read and checked before anything is written;
// throws InputError naming the file for a missing or bad one.
TrackExportReport ExportPedestrianTracks(const std::filesystem::path& corpus, const std::filesystem::path& output,
                                         const TrackExportOptions& options = {});

}  // namespace futureloc::corpus
