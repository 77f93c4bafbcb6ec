// What the process has used so far: the peak resident set, for the timing
// tables of long runs (eval's report, docs/performance.md).
#pragma once

#include <sys/resource.h>

#include <cstddef>

namespace futureloc {

// The largest resident set the process has had since it started, in bytes
// (getrusage; Linux counts kilobytes). Monotone: a stage's figure is the
// peak up to its end.
inline size_t PeakResidentBytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<size_t>(usage.ru_maxrss) * 1024;
}

}  // namespace futureloc
