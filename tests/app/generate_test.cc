// `futureloc generate` and `futureloc corpus` as a user runs them: kills and
// resumes, workers, shards from the environment, bad input.
#include <csignal>
#include <map>

#include <gtest/gtest.h>

#include "core/random.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc {
namespace {
namespace fs = std::filesystem;
using testing::CommandResult;

// Four units of five frames at 320 x 240: a few seconds.
fs::path WriteConfig(const fs::path& dir) {
  fs::path path = dir / "small.yaml";
  testing::WriteTextFile(path,
                         "# two scenes, two walkers each\n"
                         "scenes: {office: 1, street: 1}\n"
                         "walkers_per_scene: 2\n"
                         "duration_s: 17\n"
                         "width: 320\n"
                         "height: 240\n"
                         "num_disparities: 48\n");
  return path;
}

// Every file under root except the shard summaries (timings), by relative path.
std::map<std::string, std::string> Files(const fs::path& root) { return testing::FilesUnder(root, "shards/"); }

const std::map<std::string, std::string>& Reference() {
  static const std::map<std::string, std::string> files = [] {
    const fs::path dir = testing::ProgramScratchDir("generate_reference");
    fs::remove_all(dir);
    fs::create_directories(dir);
    const CommandResult r = testing::RunFutureloc({"generate", "--config", WriteConfig(dir).string(), "-o", (dir / "c").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    auto result = Files(dir / "c");
    fs::remove_all(dir);
    return result;
  }();
  return files;
}

TEST(Generate, UninterruptedRunWritesACompleteCorpus) {
  const auto& files = Reference();
  EXPECT_TRUE(files.count("corpus.json"));
  EXPECT_TRUE(files.count("manifest.jsonl"));
  EXPECT_TRUE(files.count("scenes/office-s00.glb"));
  EXPECT_EQ(testing::Lines(files.at("manifest.jsonl")).size(), 20u);
}

TEST(Generate, TwentyKillsInARowAndResumesEqualAnUninterruptedRun) {
  const fs::path dir = testing::ScratchDir();
  const std::string config = WriteConfig(dir).string(), out = (dir / "c").string();
  // SIGKILL at 20 points spread over a run (seeded: the same points every
  // time), alternating one and two workers; each run resumes the last.
  Rng rng(20);
  int killed = 0;
  for (int attempt = 0; attempt < 20; ++attempt) {
    const double seconds = rng.Uniform(0.05, 1.0);
    const CommandResult r = testing::RunFuturelocAndSignal(
        {"generate", "--config", config, "-o", out, "--resume", "-j", attempt % 2 ? "2" : "1"}, {}, seconds, SIGKILL);
    killed += r.signaled && r.signal == SIGKILL;
  }
  EXPECT_GE(killed, 15);  // nearly every run died part way
  const CommandResult finish = testing::RunFutureloc({"generate", "--config", config, "-o", out, "--resume"});
  ASSERT_EQ(finish.exit_code, 0) << finish.err;
  EXPECT_EQ(Files(out), Reference());
  const CommandResult verify = testing::RunFutureloc({"corpus", "verify", out});
  EXPECT_EQ(verify.exit_code, 0) << verify.err;
  EXPECT_NE(verify.out.find(": ok"), std::string::npos) << verify.out;
}

TEST(Generate, WorkersGiveTheSameCorpus) {
  const fs::path dir = testing::ScratchDir();
  const CommandResult r =
      testing::RunFutureloc({"generate", "--config", WriteConfig(dir).string(), "-o", (dir / "c").string(), "-j", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Files(dir / "c"), Reference());
}

TEST(Generate, SigtermStopsCleanlyAndResumeCompletes) {
  const fs::path dir = testing::ScratchDir();
  const std::string config = WriteConfig(dir).string(), out = (dir / "c").string();
  const CommandResult stopped = testing::RunFuturelocAndSignal({"generate", "--config", config, "-o", out}, {}, 1.2, SIGTERM);
  ASSERT_FALSE(stopped.signaled);
  EXPECT_EQ(stopped.exit_code, 1);
  EXPECT_NE(stopped.err.find("interrupted"), std::string::npos) << stopped.err;
  EXPECT_NE(stopped.err.find("--resume"), std::string::npos) << stopped.err;
  // Without --resume the started units are not touched.
  const CommandResult again = testing::RunFutureloc({"generate", "--config", config, "-o", out});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("--resume"), std::string::npos) << again.err;
  const CommandResult resumed = testing::RunFutureloc({"generate", "--config", config, "-o", out, "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(Files(out), Reference());
}

TEST(Generate, AFullDiskIsReportedAndResumeCompletes) {
  const fs::path dir = testing::ScratchDir();
  const std::string config = WriteConfig(dir).string(), out = (dir / "c").string();
  const CommandResult full = testing::RunFutureloc({"generate", "--config", config, "-o", out}, {"FUTURELOC_FAIL_WRITE_AT=40"});
  EXPECT_EQ(full.exit_code, 1);
  EXPECT_NE(full.err.find("No space left on device"), std::string::npos) << full.err;
  EXPECT_EQ(testing::Lines(full.err).back().rfind("futureloc: error: ", 0), 0u) << full.err;
  for (const auto& entry : fs::recursive_directory_iterator(out)) EXPECT_EQ(entry.path().filename().string().find(".fltmp-"), std::string::npos);
  EXPECT_FALSE(fs::exists(fs::path(out) / "manifest.jsonl"));
  const CommandResult resumed = testing::RunFutureloc({"generate", "--config", config, "-o", out, "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(Files(out), Reference());
}

TEST(Generate, ShardsFromSlurmAndKubernetesEnvironments) {
  const fs::path dir = testing::ScratchDir();
  const std::string config = WriteConfig(dir).string(), out = (dir / "c").string();
  const CommandResult slurm = testing::RunFutureloc({"generate", "--config", config, "-o", out},
                                                    {"SLURM_ARRAY_TASK_ID=1", "SLURM_ARRAY_TASK_COUNT=2"});
  ASSERT_EQ(slurm.exit_code, 0) << slurm.err;
  EXPECT_TRUE(fs::exists(fs::path(out) / "shards" / "shard-0001-of-0002.json"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "manifest.jsonl"));  // not all shards are done
  const CommandResult early = testing::RunFutureloc({"corpus", "index", out});
  EXPECT_EQ(early.exit_code, 1);
  EXPECT_NE(early.err.find("incomplete"), std::string::npos) << early.err;
  const CommandResult kubernetes = testing::RunFutureloc({"generate", "--config", config, "-o", out, "--num-shards", "2"},
                                                         {"JOB_COMPLETION_INDEX=0"});
  ASSERT_EQ(kubernetes.exit_code, 0) << kubernetes.err;
  const CommandResult index = testing::RunFutureloc({"corpus", "index", out});
  ASSERT_EQ(index.exit_code, 0) << index.err;
  EXPECT_EQ(Files(out), Reference());
}

TEST(Generate, BadInputGetsOneClearLine) {
  const fs::path dir = testing::ScratchDir();
  testing::WriteTextFile(dir / "typo.yaml", "scenes: {office: 1}\nwalkers_per_scen: 2\n");
  const CommandResult typo = testing::RunFutureloc({"generate", "--config", (dir / "typo.yaml").string(), "-o", (dir / "a").string()});
  EXPECT_EQ(typo.exit_code, 1);
  ASSERT_EQ(testing::Lines(typo.err).size(), 1u) << typo.err;
  EXPECT_NE(typo.err.find("typo.yaml: walkers_per_scen: unknown key"), std::string::npos) << typo.err;
  EXPECT_FALSE(fs::exists(dir / "a"));

  const CommandResult preset = testing::RunFutureloc({"generate", "--preset", "huge", "-o", (dir / "b").string()});
  EXPECT_EQ(preset.exit_code, 2);
  const CommandResult shard = testing::RunFutureloc({"generate", "--preset", "tiny", "--shard", "2", "--num-shards", "2",
                                                     "-o", (dir / "b").string()});
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.err.find("shard 2 of 2"), std::string::npos) << shard.err;

  // A directory with something else in it is left alone.
  fs::create_directories(dir / "mine");
  testing::WriteTextFile(dir / "mine" / "thesis.tex", "years of work");
  const CommandResult occupied = testing::RunFutureloc({"generate", "--preset", "tiny", "-o", (dir / "mine").string()});
  EXPECT_EQ(occupied.exit_code, 1);
  EXPECT_NE(occupied.err.find("not empty"), std::string::npos) << occupied.err;
  EXPECT_EQ(testing::ReadTextFile(dir / "mine" / "thesis.tex"), "years of work");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "mine"), fs::directory_iterator()), 1);

  // An output path under a file.
  testing::WriteTextFile(dir / "file", "x");
  const CommandResult unwritable = testing::RunFutureloc({"generate", "--preset", "tiny", "-o", (dir / "file" / "c").string()});
  EXPECT_EQ(unwritable.exit_code, 1);
  EXPECT_EQ(testing::Lines(unwritable.err).size(), 1u) << unwritable.err;
}

TEST(Generate, VerifyNamesADamagedFile) {
  const fs::path dir = testing::ScratchDir();
  const std::string out = (dir / "c").string();
  ASSERT_EQ(testing::RunFutureloc({"generate", "--config", WriteConfig(dir).string(), "-o", out}).exit_code, 0);
  const fs::path victim = fs::path(out) / "episodes" / "0002-street-s00-w00" / "000001_depth_mm.png";
  std::string bytes = testing::ReadTextFile(victim);
  bytes[bytes.size() / 3] ^= 0x40;
  testing::WriteTextFile(victim, bytes);
  const CommandResult verify = testing::RunFutureloc({"corpus", "verify", out});
  EXPECT_EQ(verify.exit_code, 1);
  EXPECT_NE(verify.err.find(victim.string() + ": checksum mismatch"), std::string::npos) << verify.err;
}

}  // namespace
}  // namespace futureloc
