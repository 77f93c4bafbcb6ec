#include "tests/test_utility/test_utility.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

extern char** environ;

namespace futureloc::testing {
namespace fs = std::filesystem;

namespace {

fs::path ScratchRoot() {
  const char* tmp = std::getenv("TMPDIR");
  return fs::path(tmp && *tmp ? tmp : "/tmp") / ("futureloc-tests-" + std::to_string(::getuid()));
}

// The scratch directories made so far, by whom they belong to: the running
// test, or the program (made outside a test, or shared by its tests).
struct ScratchRegistry {
  std::mutex mutex;
  std::vector<fs::path> of_test;
  std::vector<fs::path> of_program;
};

ScratchRegistry& Registry() {
  static ScratchRegistry registry;
  return registry;
}

bool KeepAllScratch() {
  const char* keep = std::getenv("FUTURELOC_KEEP_TEST_SCRATCH");
  return keep && *keep && std::string(keep) != "0";
}

// Takes the registry's `list`, and removes its directories when `passed`,
// else says where they are (on stderr, under the failure's report).
void Release(std::vector<fs::path> ScratchRegistry::*list, bool passed) {
  std::vector<fs::path> dirs;
  {
    const std::lock_guard<std::mutex> lock(Registry().mutex);
    dirs.swap(Registry().*list);
  }
  for (const fs::path& dir : dirs) {
    if (!passed) {
      std::cerr << "scratch kept: " << dir.string() << "\n";
    } else if (!KeepAllScratch()) {
      std::error_code error;
      fs::remove_all(dir, error);
    }
  }
}

class ScratchCleanup : public ::testing::EmptyTestEventListener {
 public:
  void OnTestEnd(const ::testing::TestInfo& info) override {
    Release(&ScratchRegistry::of_test, !info.result()->Failed());
  }
  void OnTestProgramEnd(const ::testing::UnitTest& unit) override {
    Release(&ScratchRegistry::of_program, unit.Passed());
  }
};

// A fresh, empty directory `name`-<pid> under the scratch root, registered
// as the running test's or the program's.
fs::path FreshScratch(const std::string& name, bool of_program) {
  const fs::path dir = ScratchRoot() / (name + "-" + std::to_string(::getpid()));
  {
    ScratchRegistry& registry = Registry();
    const std::lock_guard<std::mutex> lock(registry.mutex);
    std::vector<fs::path>& list = of_program ? registry.of_program : registry.of_test;
    if (std::find(list.begin(), list.end(), dir) == list.end()) list.push_back(dir);
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

fs::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
  for (char& c : name)
    if (c == '/') c = '_';
  return FreshScratch(name, info == nullptr);
}

fs::path ProgramScratchDir(const std::string& name) { return FreshScratch(name, true); }

void InstallScratchCleanup() { ::testing::UnitTest::GetInstance()->listeners().Append(new ScratchCleanup); }

void WriteTextFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadTextFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

namespace {

// How long one command may run before it counts as hung: long enough for the
// slowest command of any test under the sanitizers.
double CommandLimitSeconds() {
  const char* value = std::getenv("FUTURELOC_TEST_COMMAND_LIMIT_S");
  const double limit = value ? std::atof(value) : 0.0;
  return limit > 0.0 ? limit : 300.0;
}

std::string FirstLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// What each thread of `pid` and of its children is blocked in: its name, its
// kernel wait channel and its system call (number and arguments), from /proc.
std::string DescribeProcess(pid_t pid) {
  std::vector<pid_t> processes = {pid};
  std::error_code error;
  for (const auto& entry : fs::directory_iterator("/proc", error)) {
    const std::string stat = FirstLine(entry.path() / "stat");
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 1));
    std::string state;
    long parent = 0;
    fields >> state >> parent;
    if (parent == pid) processes.push_back(static_cast<pid_t>(std::atol(entry.path().filename().c_str())));
  }
  std::ostringstream text;
  for (const pid_t process : processes) {
    const fs::path proc = fs::path("/proc") / std::to_string(process);
    std::string command = ReadTextFile(proc / "cmdline");
    for (char& c : command)
      if (c == '\0') c = ' ';
    text << "  process " << process << ": " << command << "\n";
    for (const auto& task : fs::directory_iterator(proc / "task", error))
      text << "    thread " << task.path().filename().string() << " (" << FirstLine(task.path() / "comm") << "): wchan "
           << FirstLine(task.path() / "wchan") << ", syscall " << FirstLine(task.path() / "syscall") << "\n";
  }
  return text.str();
}

}  // namespace

CommandResult RunFutureloc(const std::vector<std::string>& args, const std::vector<std::string>& extra_env) {
  return RunFuturelocAndSignal(args, extra_env, -1.0, 0);
}

CommandResult RunFuturelocAndSignal(const std::vector<std::string>& args, const std::vector<std::string>& extra_env,
                                    double signal_after_s, int signal_number) {
  const char* bin = std::getenv("FUTURELOC_BIN");
  CommandResult result;
  if (!bin) {
    result.err = "FUTURELOC_BIN is not set (run the tests through ctest)";
    return result;
  }
  const fs::path dir = fs::temp_directory_path() / ("futureloc-run-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out_path = dir / "stdout", err_path = dir / "stderr";
  std::vector<std::string> argv_storage = {bin};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_storage;
  for (char** e = environ; *e; ++e) env_storage.push_back(*e);
  env_storage.insert(env_storage.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> envp;
  for (std::string& e : env_storage) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, bin, &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    result.err = "cannot start " + std::string(bin);
    return result;
  }
  int status = 0;
  struct rusage usage = {};
  const auto start = std::chrono::steady_clock::now();
  const auto signal_at = start + std::chrono::duration<double>(signal_after_s);
  const auto hung_at = start + std::chrono::duration<double>(CommandLimitSeconds());
  bool signalled = false;
  // Polled rather than waited for, so that a command that hangs is described
  // and killed here (the test then fails with what it was doing) instead of
  // the whole test binary being killed by CTest's timeout without a word.
  while (wait4(pid, &status, WNOHANG, &usage) != pid) {
    const auto now = std::chrono::steady_clock::now();
    if (signal_after_s >= 0.0 && !signalled && now >= signal_at) {
      ::kill(pid, signal_number);
      signalled = true;
    }
    if (now >= hung_at) {
      result.hang = DescribeProcess(pid);
      ::kill(pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      ADD_FAILURE() << "futureloc " << ::testing::PrintToString(args) << " did not end within " << CommandLimitSeconds()
                    << " s (FUTURELOC_TEST_COMMAND_LIMIT_S); it was killed. Its state:\n"
                    << result.hang << "its stderr:\n"
                    << ReadTextFile(err_path);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  result.peak_rss_bytes = static_cast<size_t>(usage.ru_maxrss) * 1024;  // Linux reports kilobytes
  if (WIFSIGNALED(status)) {
    result.signaled = true;
    result.signal = WTERMSIG(status);
  } else {
    result.exit_code = WEXITSTATUS(status);
  }
  result.out = ReadTextFile(out_path);
  result.err = ReadTextFile(err_path);
  fs::remove_all(dir);
  return result;
}

std::map<std::string, std::string> FilesUnder(const fs::path& root, const std::string& skip_prefix) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const std::string relative = fs::relative(entry.path(), root).generic_string();
    if (skip_prefix.empty() || relative.rfind(skip_prefix, 0) != 0) files[relative] = ReadTextFile(entry.path());
  }
  return files;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream stream(text);
  std::string line;
  while (std::getline(stream, line))
    if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace futureloc::testing
