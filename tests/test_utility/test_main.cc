// The main of every test program: quiet logs (warnings and errors only),
// llvmpipe pinned to one thread so that renders repeat byte for byte, and
// scratch directories removed once their tests pass.
#include <cstdlib>

#include <gtest/gtest.h>

#include "core/log.h"
#include "tests/test_utility/test_utility.h"

int main(int argc, char** argv) {
  ::setenv("LP_NUM_THREADS", "1", 0);
  futureloc::SetLogLevel(futureloc::LogLevel::kWarning);
  ::testing::InitGoogleTest(&argc, argv);
  futureloc::testing::InstallScratchCleanup();
  return RUN_ALL_TESTS();
}
