#include "tests/test_utility/test_utility.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

extern char** environ;

namespace futureloc::testing {
namespace fs = std::filesystem;

fs::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
  for (char& c : name)
    if (c == '/') c = '_';
  const char* tmp = std::getenv("TMPDIR");
  fs::path dir = fs::path(tmp ? tmp : "/tmp") / ("futureloc-tests-" + std::to_string(::getuid())) /
                 (name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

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
  if (signal_after_s >= 0.0) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(signal_after_s);
    bool exited = false;
    while (std::chrono::steady_clock::now() < deadline)
      if (wait4(pid, &status, WNOHANG, &usage) == pid) {
        exited = true;
        break;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    if (!exited) {
      ::kill(pid, signal_number);
      wait4(pid, &status, 0, &usage);
    }
  } else {
    wait4(pid, &status, 0, &usage);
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
