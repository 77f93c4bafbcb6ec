// Helpers shared by the tests: a scratch directory per test and a way to run
// the `futureloc` program and capture what it prints.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace futureloc::testing {

// A fresh, empty directory for the running test (removed and recreated on
// each call), under $TMPDIR/futureloc-tests-<uid>/. It is removed when the
// test passes and kept (its path printed) when it fails; called outside a
// test, it lives until the program ends. FUTURELOC_KEEP_TEST_SCRATCH=1
// keeps every one.
std::filesystem::path ScratchDir();

// A fresh, empty directory named `name` for data that several tests of the
// program share (a corpus generated once, say): removed when the program
// ends with every test passed, kept otherwise.
std::filesystem::path ProgramScratchDir(const std::string& name);

// Makes ScratchDir() and ProgramScratchDir() clean up after themselves (the
// test programs' main installs it): a full test run leaves no data behind,
// which on a CI machine of a few gigabytes of disk is the difference between
// passing and "No space left on device".
void InstallScratchCleanup();

void WriteTextFile(const std::filesystem::path& path, const std::string& text);
std::string ReadTextFile(const std::filesystem::path& path);

struct CommandResult {
  int exit_code = -1;  // valid when !signaled
  bool signaled = false;
  int signal = 0;
  std::string out;
  std::string err;
  size_t peak_rss_bytes = 0;  // the child's peak resident set size (getrusage's ru_maxrss)
  std::string hang;           // what it was blocked in, if it was killed for running too long
};

// Runs the futureloc binary (FUTURELOC_BIN, set by CTest) with `args`. A
// command still running after FUTURELOC_TEST_COMMAND_LIMIT_S seconds (default
// 300) is described (CommandResult::hang), killed, and fails the test.
CommandResult RunFutureloc(const std::vector<std::string>& args, const std::vector<std::string>& extra_env = {});

// The same, sending `signal_number` (e.g. SIGKILL) after `signal_after_s`
// seconds unless the program has exited by then.
CommandResult RunFuturelocAndSignal(const std::vector<std::string>& args, const std::vector<std::string>& extra_env,
                                    double signal_after_s, int signal_number);

// Every file under `root` by relative path (generic form) with its bytes,
// leaving out those whose path starts with `skip_prefix` (e.g. "shards/").
std::map<std::string, std::string> FilesUnder(const std::filesystem::path& root, const std::string& skip_prefix = "");

// The lines of `text`, without empty ones.
std::vector<std::string> Lines(const std::string& text);

}  // namespace futureloc::testing
