// Shared pieces of the command-line program: how subcommands hand their work
// to main, and option groups that several commands take.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenes/scene_io.h"

namespace futureloc::app {

// A subcommand's callback stores the work here; main runs it after parsing,
// so parse errors (exit 2) and run errors (exit 1) stay apart.
using Action = std::function<void()>;

void RegisterSceneCommands(CLI::App& app, Action& action);
void RegisterDemoCommand(CLI::App& app, Action& action);
void RegisterVersionCommand(CLI::App& app, Action& action);
void RegisterRenderCommand(CLI::App& app, Action& action);
void RegisterSimulateCommand(CLI::App& app, Action& action);
void RegisterPredictorCommands(CLI::App& app, Action& action);  // stereo, egospace, train, predict
void RegisterCorpusCommands(CLI::App& app, Action& action);     // generate, corpus ...
void RegisterEvalCommands(CLI::App& app, Action& action);       // eval, stress

// Adds a check to every FLOAT option of `app` and its subcommands: NaN and
// infinity (also "1e999", which overflows) are bad usage, refused while the
// command line is parsed, before any file is read or written.
void RequireFiniteNumbers(CLI::App& app);

// --unit-scale, --up, --ground-pattern, --door-pattern, --indoor/--outdoor for commands that load meshes.
struct LoadFlags {
  double unit_scale = 1.0;
  std::string up = "y";
  std::string ground_pattern;
  std::optional<std::string> door_pattern;  // unset: scenes::LoadOptions' default for the environment
  int level = -1;  // scenes::LoadOptions::walk_level
  bool indoor = false;
  bool outdoor = false;
  double import_memory_limit_gb = 8.0;  // scenes::LoadOptions::import_limits
  double import_time_limit_s = 600.0;
  scenes::LoadOptions ToOptions() const;  // throws UsageError
};
void AddLoadFlags(CLI::App* command, LoadFlags& flags);

// Accepts a decimal integer in [0, 2^64): seeds, where 0 is a seed like any other.
extern const CLI::Validator kSeed;

// "1.5,2,3" -> {1.5, 2, 3}; throws UsageError naming `option` unless there
// are exactly `count` finite numbers.
std::vector<double> ParseNumberList(const std::string& text, size_t count, const std::string& option);

// Throws UsageError unless `path` ends in one of `extensions` (".glb,.obj").
void RequireExtension(const std::filesystem::path& path, const std::string& extensions, const std::string& what);
// Runs this program (/proc/self/exe) with `args`, its output going where
// ours goes; throws Error naming the step when it does not exit 0.
void RunSelf(const std::vector<std::string>& args);

// Creates the parent directory of an output file if needed.
void PrepareOutputFile(const std::filesystem::path& path);

}  // namespace futureloc::app
