// Numerical faults at the command line's boundary (issue 8): NaN, infinity
// and overflowing numbers in every numeric flag of every command, in depth
// images, calibrations, corpus configs and training manifests. Each is
// refused with one line naming the flag or the file (exit 2 for flags, 1 for
// files), leaves no output behind, or, for depth pixels, counts as "no
// measurement" and never reaches the outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/camera_io.h"
#include "core/image.h"
#include "core/npy.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::Lines;
using testing::RunFutureloc;

struct FlagSpec {
  std::string name;  // e.g. "--yaw"
  int values = 1;    // "FLOAT x 3" takes three
};

struct CommandSpec {
  std::vector<std::string> path;      // e.g. {"scene", "make"}
  std::vector<FlagSpec> float_flags;  // every FLOAT option
  std::vector<std::string> required;  // options marked REQUIRED
};

std::vector<std::string> SubcommandsOf(const std::vector<std::string>& path) {
  std::vector<std::string> args = path;
  args.push_back("--help");
  const CommandResult help = RunFutureloc(args);
  std::vector<std::string> names;
  bool in_list = false;
  for (const std::string& line : Lines(help.out + help.err)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_list = true;
      continue;
    }
    std::smatch m;
    if (in_list && std::regex_match(line, m, std::regex(R"(  ([a-z][a-z-]*)\s.*)"))) names.push_back(m[1]);
  }
  return names;
}

CommandSpec DescribeCommand(const std::vector<std::string>& path) {
  std::vector<std::string> args = path;
  args.push_back("--help");
  const CommandResult help = RunFutureloc(args);
  EXPECT_EQ(help.exit_code, 0) << help.err;
  CommandSpec spec{path, {}, {}};
  for (const std::string& line : Lines(help.out)) {
    std::smatch m;
    // "  --yaw FLOAT=0   ...", "  --intrinsics FLOAT x 4   ...", "  -o,--output TEXT REQUIRED ..."
    if (!std::regex_match(line, m,
                          std::regex(R"(\s+(?:-\w,)?(--[a-z][a-z-]*) ([A-Z:]+)((?: x \d+)?)\S*( REQUIRED)?.*)")))
      continue;
    if (m[2].str().rfind("FLOAT", 0) == 0)
      spec.float_flags.push_back({m[1], m[3].length() > 0 ? std::stoi(m[3].str().substr(3)) : 1});
    if (m[4].matched) spec.required.push_back(m[1]);
  }
  return spec;
}

// Every command and subcommand, found from the help so that a new flag is
// swept without editing this test.
std::vector<CommandSpec> AllCommands() {
  std::vector<CommandSpec> commands;
  for (const std::string& name : SubcommandsOf({})) {
    const std::vector<std::string> children = SubcommandsOf({name});
    if (children.empty()) commands.push_back(DescribeCommand({name}));
    for (const std::string& child : children) commands.push_back(DescribeCommand({name, child}));
  }
  return commands;
}

void ExpectOneLineNaming(const CommandResult& result, const std::string& must_contain, const std::string& context) {
  ASSERT_FALSE(result.signaled) << context << ": killed by signal " << result.signal;
  const std::vector<std::string> lines = Lines(result.err);
  ASSERT_EQ(lines.size(), 1u) << context << ":\n" << result.err;
  EXPECT_NE(lines[0].find("error"), std::string::npos) << context << ": " << lines[0];
  EXPECT_NE(lines[0].find(must_contain), std::string::npos) << context << ": " << lines[0];
}

TEST(NumericalFaults, EveryNumericFlagOfEveryCommandRefusesNaNInfinityAndOverflow) {
  const fs::path dir = testing::ScratchDir();
  const std::vector<CommandSpec> commands = AllCommands();
  size_t swept = 0;
  std::set<std::string> seen;
  for (const CommandSpec& command : commands)
    for (const FlagSpec& flag : command.float_flags)
      for (const std::string value : {"nan", "inf", "-inf", "1e999"}) {
        const fs::path output = dir / ("out_" + std::to_string(swept));
        std::vector<std::string> args = command.path;
        // Required options get paths that do not exist: the flag must be
        // refused while parsing, before any file is opened.
        for (const std::string& required : command.required) {
          if (required == flag.name) continue;
          args.push_back(required);
          args.push_back(required == "--output" ? output.string() : (dir / "absent").string());
        }
        args.push_back(flag.name);
        for (int i = 0; i < flag.values; ++i) args.push_back(i == 0 ? value : "1");
        const std::string context = fmt::format("{} {} {}", fmt::join(command.path, " "), flag.name, value);
        const CommandResult result = RunFutureloc(args);
        EXPECT_EQ(result.exit_code, 2) << context << ": " << result.err;
        ExpectOneLineNaming(result, flag.name, context);
        EXPECT_FALSE(fs::exists(output)) << context << " wrote " << output;
        ++swept;
        seen.insert(command.path.front());
      }
  // The sweep must have found the commands that take numbers.
  for (const char* name : {"render", "simulate", "stereo", "egospace", "train", "predict", "eval", "stress"})
    EXPECT_TRUE(seen.count(name)) << name << " has no FLOAT flag in its help";
  EXPECT_GT(swept, 150u);
}

TEST(NumericalFaults, NumbersInsideCommaListsAreCheckedToo) {
  const fs::path dir = testing::ScratchDir();
  const std::string absent = (dir / "absent").string(), out = (dir / "out").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"render", "--scene", absent, "--at", "0,inf", "-o", out}, "--at"},
      {{"render", "--scene", absent, "--at", "0,0", "--person", "1,nan,0", "-o", out}, "--person"},
      {{"egospace", "--depth", absent, "--intrinsics", absent, "--eye-height-range", "1.2,inf", "-o", out},
       "--eye-height-range"},
      {{"egospace", "--depth", absent, "--intrinsics", absent, "--gravity", "0,nan,0", "-o", out}, "--gravity"},
      {{"train", "--corpus", absent, "--pitch-bins", "nan,21", "-o", out + ".flm"}, "--pitch-bins"},
  };
  for (const auto& [args, flag] : cases) {
    const CommandResult result = RunFutureloc(args);
    const std::string context = fmt::format("{}", fmt::join(args, " "));
    EXPECT_EQ(result.exit_code, 2) << context << ": " << result.err;
    ExpectOneLineNaming(result, flag, context);
    EXPECT_FALSE(fs::exists(out)) << context;
    EXPECT_FALSE(fs::exists(out + ".flm")) << context;
  }
}

// A depth image of a floor in front of a camera 1.6 m above it, pitched down.
Image<float> FloorDepth(const PinholeCamera& camera) {
  Image<float> depth(camera.width, camera.height, 1, 0.0f);
  const double pitch = 0.3, height = 1.6;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      // Ray in camera coordinates (x right, y down, z forward), pitched down.
      const double ry = (y - camera.cy) / camera.fy, rz = 1.0;
      const double down = ry * std::cos(pitch) + rz * std::sin(pitch);
      if (down > 1e-3) depth.at(x, y) = static_cast<float>(height / down);
    }
  return depth;
}

TEST(NumericalFaults, NonFiniteDepthPixelsCountAsMissingAndNeverReachTheOutputs) {
  const fs::path dir = testing::ScratchDir();
  const PinholeCamera camera = PinholeCamera::FromHorizontalFov(160, 120, 90.0);
  testing::WriteTextFile(dir / "cam.json", IntrinsicsToJson(camera).dump());
  Image<float> clean = FloorDepth(camera);
  Image<float> faulty = clean;
  // Every fourth pixel of a band: NaN, +Inf, -Inf or negative; the same
  // pixels are zero ("no measurement") in the reference.
  const float faults[] = {NAN, INFINITY, -INFINITY, -2.0f};
  for (int y = 60; y < 100; ++y)
    for (int x = 0; x < camera.width; x += 4) {
      faulty.at(x, y) = faults[(x / 4 + y) % 4];
      clean.at(x, y) = 0.0f;
    }
  WriteNpy(dir / "clean.npy", clean);
  WriteNpy(dir / "faulty.npy", faulty);
  for (const char* name : {"clean", "faulty"}) {
    const CommandResult result =
        RunFutureloc({"egospace", "--depth", (dir / (std::string(name) + ".npy")).string(), "--intrinsics",
                      (dir / "cam.json").string(), "--pitch-prior", "17", "-o", (dir / name).string()});
    ASSERT_EQ(result.exit_code, 0) << name << ": " << result.err;
  }
  const auto clean_files = testing::FilesUnder(dir / "clean"), faulty_files = testing::FilesUnder(dir / "faulty");
  ASSERT_FALSE(clean_files.empty());
  EXPECT_EQ(clean_files, faulty_files) << "NaN, infinite or negative depths changed the outputs";
  for (const auto& [name, bytes] : faulty_files) {
    EXPECT_EQ(bytes.find("nan"), std::string::npos) << name;
    EXPECT_EQ(bytes.find("inf"), std::string::npos) << name;
  }
  // Nothing but faults: refused, naming the file.
  WriteNpy(dir / "all_nan.npy", Image<float>(camera.width, camera.height, 1, NAN));
  const CommandResult all_nan = RunFutureloc({"egospace", "--depth", (dir / "all_nan.npy").string(), "--intrinsics",
                                              (dir / "cam.json").string(), "-o", (dir / "all_nan").string()});
  EXPECT_EQ(all_nan.exit_code, 1) << all_nan.err;
  ExpectOneLineNaming(all_nan, "all_nan.npy", "an all-NaN depth image");
  EXPECT_FALSE(fs::exists(dir / "all_nan" / "egospace.npy"));
}

TEST(NumericalFaults, NonFiniteCalibrationValuesAreRefusedNamingTheFile) {
  const fs::path dir = testing::ScratchDir();
  const PinholeCamera camera = PinholeCamera::FromHorizontalFov(160, 120, 90.0);
  WriteNpy(dir / "depth.npy", FloorDepth(camera));
  // OpenCV calibration YAML (read with yaml-cpp) can spell NaN and infinity.
  const std::string matrix_template =
      "%YAML:1.0\n---\nimage_width: 160\nimage_height: 120\ncamera_matrix: !!opencv-matrix\n"
      "  rows: 3\n  cols: 3\n  dt: d\n  data: [ {}, 0., 80., 0., 80., 60., 0., 0., 1. ]\n";
  int n = 0;
  for (const std::string value : {".nan", ".inf", "-.inf", "1e999", "0"}) {
    const fs::path calibration = dir / fmt::format("cam{}.yaml", n++);
    testing::WriteTextFile(calibration, fmt::format(fmt::runtime(matrix_template), value));
    const fs::path out = dir / ("out" + std::to_string(n));
    const CommandResult result = RunFutureloc({"egospace", "--depth", (dir / "depth.npy").string(), "--intrinsics",
                                               calibration.string(), "-o", out.string()});
    EXPECT_EQ(result.exit_code, 1) << value << ": " << result.err;
    ExpectOneLineNaming(result, calibration.filename().string(), "fx = " + value);
    EXPECT_FALSE(fs::exists(out / "egospace.npy")) << value;
  }
}

TEST(NumericalFaults, EveryNumericCorpusConfigFieldRefusesNaNAndInfinity) {
  const fs::path dir = testing::ScratchDir();
  const CommandResult schema = RunFutureloc({"corpus", "schema"});
  ASSERT_EQ(schema.exit_code, 0) << schema.err;
  const nlohmann::json properties = nlohmann::json::parse(schema.out).at("properties");
  size_t fields = 0;
  for (const auto& [field, property] : properties.items()) {
    if (!property.contains("type")) continue;
    const std::string type = property["type"].get<std::string>();
    if (type != "number" && type != "integer") continue;
    ++fields;
    for (const std::string value : {".nan", ".inf", "-.inf", "1e999"}) {
      const fs::path config = dir / (field + ".yaml");
      testing::WriteTextFile(config,
                             fmt::format("format: futureloc-corpus-config\nversion: 1\n{}: {}\n", field, value));
      const fs::path out = dir / ("corpus_" + field);
      const CommandResult result =
          RunFutureloc({"generate", "--preset", "tiny", "--config", config.string(), "-o", out.string()});
      const std::string context = fmt::format("{} = {}", field, value);
      EXPECT_EQ(result.exit_code, 1) << context << ": " << result.err;
      ExpectOneLineNaming(result, config.filename().string(), context);
      if (!Lines(result.err).empty()) {
        EXPECT_NE(Lines(result.err)[0].find(field), std::string::npos) << context;
      }
      EXPECT_FALSE(fs::exists(out)) << context;
    }
  }
  EXPECT_GE(fields, 10u) << "the schema lists too few numeric fields";
}

TEST(NumericalFaults, OverflowingNumbersInATrainingManifestAreRefusedNamingTheFile) {
  const fs::path dir = testing::ScratchDir();
  const PinholeCamera camera = PinholeCamera::FromHorizontalFov(160, 120, 90.0);
  WriteNpy(dir / "depth.npy", FloorDepth(camera));
  nlohmann::json future = nlohmann::json::array();
  for (int i = 1; i <= 20; ++i) future.push_back({0.0, 0.0, 0.5 * i});
  const nlohmann::json record = {{"frame", 0},
                                 {"depth", "depth.npy"},
                                 {"intrinsics", IntrinsicsToJson(camera)},
                                 {"world_from_camera", {0.0, 1.6, 0.0, 1.0, 0.0, 0.0, 0.0}},
                                 {"future_rate_hz", 2.0},
                                 {"future_world", future}};
  // JSON has no NaN; a number too large for a double is how a writer's
  // infinity arrives. Replace one number at a time.
  const std::string good = record.dump();
  const std::vector<std::pair<std::string, std::string>> faults = {
      {"\"future_rate_hz\":2.0", "\"future_rate_hz\":1e999"},
      {"[0.0,0.0,0.5]", "[0.0,0.0,1e999]"},
      {"\"world_from_camera\":[0.0,1.6", "\"world_from_camera\":[0.0,-1e999"},
  };
  for (const auto& [from, to] : faults) {
    std::string line = good;
    ASSERT_NE(line.find(from), std::string::npos) << from << " not in " << good;
    line.replace(line.find(from), from.size(), to);
    std::string manifest;
    for (int copy = 0; copy < 3; ++copy) manifest += line + "\n";
    testing::WriteTextFile(dir / "manifest.jsonl", manifest);
    const fs::path model = dir / "model.flm";
    const CommandResult result = RunFutureloc({"train", "--corpus", dir.string(), "-o", model.string()});
    EXPECT_EQ(result.exit_code, 1) << to << ": " << result.err;
    ExpectOneLineNaming(result, "manifest.jsonl", to);
    EXPECT_FALSE(fs::exists(model)) << to;
  }
}

}  // namespace
}  // namespace futureloc
