#include "app/cli.h"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"

extern char** environ;

namespace futureloc::app {

const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
      const bool digits = !text.empty() && text.size() <= 20 &&
                          std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!digits || (text.size() == 20 && text > "18446744073709551615"))
        return "a seed must be an integer from 0 to 18446744073709551615, not '" + text + "'";
      return "";
    },
    "SEED");

namespace {

const CLI::Validator kFiniteNumber(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (end == text.c_str()) return "";  // not a number at all: CLI11's own conversion says so
      if (!std::isfinite(value)) return "'" + text + "' is not a finite number";
      return "";
    },
    "");

}  // namespace

void RequireFiniteNumbers(CLI::App& app) {
  for (CLI::Option* option : app.get_options())
    if (option->get_type_name().rfind("FLOAT", 0) == 0) option->check(kFiniteNumber);
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) RequireFiniteNumbers(*command);
}

scenes::LoadOptions LoadFlags::ToOptions() const {
  scenes::LoadOptions options;
  options.unit_scale = unit_scale;
  std::string axis = up;
  std::transform(axis.begin(), axis.end(), axis.begin(), ::tolower);
  if (axis == "y")
    options.up = scenes::UpAxis::kY;
  else if (axis == "z")
    options.up = scenes::UpAxis::kZ;
  else
    throw UsageError(fmt::format("--up must be y or z, not '{}'", up));
  options.ground_pattern = ground_pattern;
  options.door_pattern = door_pattern;
  options.walk_level = level;
  if (level >= 0 && !ground_pattern.empty()) throw UsageError("--level and --ground-pattern exclude each other");
  if (indoor && outdoor) throw UsageError("--indoor and --outdoor exclude each other");
  if (indoor) options.environment = scenes::Environment::kIndoor;
  if (outdoor) options.environment = scenes::Environment::kOutdoor;
  if (!(import_memory_limit_gb >= 0.0625 && import_memory_limit_gb <= 1024.0))
    throw UsageError(fmt::format("--import-memory-limit {} must lie in [0.0625, 1024] GB", import_memory_limit_gb));
  options.import_limits.memory_bytes = static_cast<size_t>(import_memory_limit_gb * double(size_t{1} << 30));
  options.import_limits.time_s = import_time_limit_s;
  // Flag values are usage errors (exit 2), found before any file is read.
  CheckAsUsage(options);
  return options;
}

void AddLoadFlags(CLI::App* command, LoadFlags& flags) {
  command->add_option("--unit-scale", flags.unit_scale, "multiply coordinates by this (0.001 for millimetres)")
      ->capture_default_str();
  command->add_option("--up", flags.up, "the file's up axis: y or z")->capture_default_str();
  command->add_option("--ground-pattern", flags.ground_pattern,
                      "regex (case-insensitive) on node, mesh or material names that marks walkable ground; "
                      "default: detect large near-horizontal surfaces at the lowest level");
  command->add_option_function<std::string>(
      "--door-pattern", [&flags](const std::string& pattern) { flags.door_pattern = pattern; },
      "regex (case-insensitive) on node, ancestor, mesh or material names that marks door leaves, left out as if "
      "open; '' keeps doors closed (default: door leaves indoors, none outdoors; docs/scenes.md)");
  command
      ->add_option("--level", flags.level,
                   "walk this level of an external mesh (its index in `scene info`'s levels, lowest first) instead "
                   "of the automatic choice")
      ->check(CLI::Range(0, 10000));
  command->add_flag("--indoor", flags.indoor, "treat an external mesh as an indoor scene");
  command->add_flag("--outdoor", flags.outdoor, "treat an external mesh as an outdoor scene");
  command
      ->add_option("--import-memory-limit", flags.import_memory_limit_gb,
                   "address space the mesh parser may use, GiB (it runs in a child process)")
      ->capture_default_str();
  command->add_option("--import-time-limit", flags.import_time_limit_s, "seconds the mesh parser may take")
      ->capture_default_str();
}

std::vector<double> ParseNumberList(const std::string& text, size_t count, const std::string& option) {
  std::vector<double> values;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    try {
      size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError(fmt::format("{}: '{}' is not a number", option, item));
    }
    start = end + 1;
  }
  if (values.size() != count)
    throw UsageError(fmt::format("{} takes {} comma-separated numbers, not '{}'", option, count, text));
  for (double v : values)
    if (!std::isfinite(v)) throw UsageError(fmt::format("{}: '{}' is not finite", option, text));
  return values;
}

void RequireExtension(const std::filesystem::path& path, const std::string& extensions, const std::string& what) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  size_t start = 0;
  while (start <= extensions.size()) {
    const size_t end = std::min(extensions.find(',', start), extensions.size());
    if (!ext.empty() && extensions.substr(start, end - start) == ext) return;
    start = end + 1;
  }
  throw UsageError(fmt::format("{} '{}' must end in {}", what, path.string(), extensions));
}

void RunSelf(const std::vector<std::string>& args) {
  std::vector<std::string> storage = {"futureloc"};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::string command;
  for (const std::string& a : args) command += (command.empty() ? "" : " ") + a;
  std::fflush(nullptr);  // our output so far comes before the child's
  pid_t pid = 0;
  const int status = posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ);
  if (status != 0) throw Error(fmt::format("cannot run 'futureloc {}': {}", command, std::strerror(status)));
  int result = 0;
  while (waitpid(pid, &result, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(result) || WEXITSTATUS(result) != 0)
    throw Error(fmt::format("'futureloc {}' failed (its message is above)", command));
}

void PrepareOutputFile(const std::filesystem::path& path) {
  if (path.has_parent_path()) EnsureDirectory(path.parent_path());
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw UsageError(fmt::format("output '{}' is a directory; give a file name", path.string()));
}

}  // namespace futureloc::app
