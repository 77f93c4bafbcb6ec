// The main of every test program: quiet logs (warnings and errors only) and
// llvmpipe pinned to one thread so that renders repeat byte for byte.
#include <cstdlib>

#include <gtest/gtest.h>

#include "core/log.h"

int main(int argc, char** argv) {
  ::setenv("LP_NUM_THREADS", "1", 0);
  futureloc::SetLogLevel(futureloc::LogLevel::kWarning);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
