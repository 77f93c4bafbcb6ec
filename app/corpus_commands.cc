// futureloc generate, and futureloc corpus verify|index|merge|schema.
//
// `generate -j N` runs N worker processes (this program's hidden
// `generate-worker`), each with its own GL context, handing them units one at
// a time over pipes: the parent keeps the queue, the progress and the totals.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/log.h"
#include "eval/corpus.h"
#include "eval/corpus_config.h"
#include "predictor/stereo.h"

extern char** environ;

namespace futureloc::app {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
void OnStopSignal(int) { g_stop.store(true); }

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a dead worker's pipe is an error to report, not a signal
}

// Images repeat byte for byte only with a fixed llvmpipe thread count, and
// stereo is single-threaded too: the workers are the parallelism, and no
// result depends on the machine's core count.
void FixRendererThreads() {
  setenv("LP_NUM_THREADS", "1", 1);
  predictor::SetStereoThreads(1);
}

struct GenerateFlags {
  std::string preset;
  std::string config;
  std::string output;
  std::optional<uint64_t> seed;
  std::string mode;
  int shard = -1, num_shards = 0;
  int jobs = 1;
  bool resume = false;
};

// --shard/--num-shards, else Slurm's array variables, else Kubernetes'
// Indexed Job index (with --num-shards or FUTURELOC_NUM_SHARDS).
std::pair<int, int> ResolveShard(const GenerateFlags& flags) {
  const auto env_int = [](const char* name) -> std::optional<long> {
    const char* value = std::getenv(name);
    if (value == nullptr || *value == '\0') return std::nullopt;
    char* end = nullptr;
    const long v = std::strtol(value, &end, 10);
    if (*end != '\0' || v < 0) throw UsageError(fmt::format("environment variable {}='{}' is not a count", name, value));
    return v;
  };
  int shard = flags.shard, count = flags.num_shards;
  if (shard < 0) {
    if (const auto id = env_int("SLURM_ARRAY_TASK_ID")) {
      shard = static_cast<int>(*id - env_int("SLURM_ARRAY_TASK_MIN").value_or(0));
      if (count == 0) count = static_cast<int>(env_int("SLURM_ARRAY_TASK_COUNT").value_or(0));
    } else if (const auto index = env_int("JOB_COMPLETION_INDEX")) {
      shard = static_cast<int>(*index);
    }
  }
  if (count == 0) count = static_cast<int>(env_int("FUTURELOC_NUM_SHARDS").value_or(0));
  if (shard < 0 && count == 0) return {0, 1};
  if (shard < 0 || count < 1 || shard >= count)
    throw UsageError(fmt::format("shard {} of {} is not a shard: give --shard I --num-shards N with 0 <= I < N", shard, count));
  return {shard, count};
}

eval::CorpusConfig ResolveConfig(const GenerateFlags& flags) {
  eval::CorpusConfig config = eval::CorpusPreset(flags.preset.empty() ? "demo" : flags.preset);
  if (!flags.config.empty()) {
    eval::CorpusConfig base = flags.preset.empty() ? eval::CorpusConfig() : config;
    if (flags.preset.empty()) base.scenes.clear();
    config = eval::ReadCorpusConfig(flags.config, base);
  }
  if (flags.seed) config.seed = *flags.seed;
  if (!flags.mode.empty()) {
    if (flags.mode != "full" && flags.mode != "features") throw UsageError("--mode must be full or features");
    config.mode = flags.mode == "full" ? eval::CorpusMode::kFull : eval::CorpusMode::kFeatures;
  }
  return config;
}

// Progress on stderr: a bar with rate and ETA on a terminal, a plain line
// every 10 s otherwise.
class Progress {
 public:
  explicit Progress(size_t total) : total_(total), start_(Clock::now()), last_(start_), tty_(isatty(2) != 0) {}
  void Frame() {
    ++done_;
    const auto now = Clock::now();
    const double since_last = std::chrono::duration<double>(now - last_).count();
    if (since_last < (tty_ ? 0.2 : 10.0) && done_ < total_) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - std::min(done_, total_)) / rate : 0.0;
    const double fraction = total_ ? static_cast<double>(std::min(done_, total_)) / static_cast<double>(total_) : 1.0;
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(fraction * kWidth);
      std::fprintf(stderr, "\r[%s%s] %zu/%zu frames  %.1f frames/s  ETA %.0f s ", std::string(filled, '#').c_str(),
                   std::string(kWidth - filled, '.').c_str(), done_, total_, rate, eta);
    } else {
      std::fprintf(stderr, "futureloc: %zu/%zu frames (%.0f%%), %.1f frames/s, ETA %.0f s\n", done_, total_,
                   100.0 * fraction, rate, eta);
    }
    std::fflush(stderr);
  }
  void Finish() {
    if (tty_) std::fputc('\n', stderr);
  }
  size_t done() const { return done_; }

 private:
  size_t total_, done_ = 0;
  Clock::time_point start_, last_;
  bool tty_;
};

struct Totals {
  size_t units = 0, frames = 0, reused = 0, skipped = 0, complete_before = 0;
  uint64_t bytes = 0;
  eval::GenerationTimes times;
  void Add(const eval::UnitReport& r) {
    ++units;
    frames += r.frames;
    reused += r.reused_frames;
    skipped += r.skipped_frames;
    bytes += r.bytes;
    if (r.already_complete) ++complete_before;
    times += r.times;
  }
};

std::string ReportLine(size_t index, const eval::UnitReport& r) {
  const eval::GenerationTimes& t = r.times;
  return fmt::format("done {} {} {} {} {} {} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f}\n", index, r.frames,
                     r.reused_frames, r.skipped_frames, r.bytes, r.already_complete ? 1 : 0, t.scene, t.simulate,
                     t.render, t.stereo, t.labels, t.egospace, t.write);
}

eval::UnitReport ParseReportLine(const std::string& line, size_t* index) {
  eval::UnitReport r;
  eval::GenerationTimes& t = r.times;
  int complete = 0;
  unsigned long long bytes = 0;
  if (std::sscanf(line.c_str(), "done %zu %zu %zu %zu %llu %d %lf %lf %lf %lf %lf %lf %lf", index, &r.frames,
                  &r.reused_frames, &r.skipped_frames, &bytes, &complete, &t.scene, &t.simulate, &t.render, &t.stereo,
                  &t.labels, &t.egospace, &t.write) != 13)
    throw InternalError("a worker sent an unreadable report: " + line);
  r.bytes = bytes;
  r.already_complete = complete != 0;
  return r;
}

struct Worker {
  pid_t pid = -1;
  int to_worker = -1, from_worker = -1;
  std::string buffer;
  bool busy = false, finished = false;
};

Worker SpawnWorker(const fs::path& output) {
  int down[2], up[2];
  if (pipe2(down, O_CLOEXEC) != 0 || pipe2(up, O_CLOEXEC) != 0) throw IoError("pipe", "cannot create a pipe for a worker");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, down[0], 0);
  posix_spawn_file_actions_adddup2(&actions, up[1], 1);
  const std::string parent = std::to_string(getpid());
  const std::string out = output.string();
  std::vector<const char*> argv = {"futureloc", "generate-worker", "--output", out.c_str(), "--parent", parent.c_str(),
                                   nullptr};
  Worker worker;
  const int status = posix_spawn(&worker.pid, "/proc/self/exe", &actions, nullptr, const_cast<char**>(argv.data()), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(down[0]);
  close(up[1]);
  if (status != 0) {
    close(down[1]);
    close(up[0]);
    throw IoError("/proc/self/exe", fmt::format("cannot start a worker process: {}", std::strerror(status)));
  }
  worker.to_worker = down[1];
  worker.from_worker = up[0];
  return worker;
}

// Hands units to `jobs` worker processes until the queue is empty.
void RunWorkers(const fs::path& output, const std::vector<eval::CorpusUnit>& units, int jobs, Progress& progress,
                Totals& totals) {
  std::vector<Worker> workers;
  for (int i = 0; i < std::min<int>(jobs, static_cast<int>(units.size())); ++i) workers.push_back(SpawnWorker(output));
  std::deque<size_t> queue;
  for (const eval::CorpusUnit& unit : units) queue.push_back(unit.index);
  bool failed = false;
  const auto hand_out = [&](Worker& w) {
    if (!queue.empty() && !failed && !g_stop.load()) {
      const std::string line = std::to_string(queue.front()) + "\n";
      queue.pop_front();
      w.busy = write(w.to_worker, line.data(), line.size()) == static_cast<ssize_t>(line.size());
      if (!w.busy) failed = true;
    }
    if (!w.busy && w.to_worker >= 0) {  // nothing more for it: EOF ends it
      close(w.to_worker);
      w.to_worker = -1;
    }
  };
  for (Worker& w : workers) hand_out(w);
  bool forwarded_stop = false;
  while (true) {
    if (g_stop.load() && !forwarded_stop) {
      for (Worker& w : workers)
        if (!w.finished) kill(w.pid, SIGTERM);
      forwarded_stop = true;
    }
    std::vector<pollfd> fds;
    std::vector<Worker*> owners;
    for (Worker& w : workers)
      if (!w.finished) {
        fds.push_back({w.from_worker, POLLIN, 0});
        owners.push_back(&w);
      }
    if (fds.empty()) break;
    if (poll(fds.data(), fds.size(), 500) < 0 && errno != EINTR) throw IoError("poll", std::strerror(errno));
    for (size_t k = 0; k < fds.size(); ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = *owners[k];
      char chunk[4096];
      const ssize_t n = read(w.from_worker, chunk, sizeof(chunk));
      if (n > 0) {
        w.buffer.append(chunk, static_cast<size_t>(n));
        size_t newline;
        while ((newline = w.buffer.find('\n')) != std::string::npos) {
          const std::string line = w.buffer.substr(0, newline + 1);
          w.buffer.erase(0, newline + 1);
          if (line == "frame\n") {
            progress.Frame();
          } else {
            size_t index = 0;
            totals.Add(ParseReportLine(line, &index));
            w.busy = false;
            hand_out(w);
          }
        }
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      // End of its output: the worker has exited.
      close(w.from_worker);
      if (w.to_worker >= 0) close(w.to_worker);
      w.to_worker = -1;
      int status = 0;
      waitpid(w.pid, &status, 0);
      w.finished = true;
      if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) failed = true;
    }
  }
  if (g_stop.load()) throw eval::GenerationInterrupted();
  if (failed || !queue.empty()) throw Error("a worker failed (its message is above); rerun with --resume to continue");
}

void RunGenerate(const GenerateFlags& flags) {
  if (flags.jobs < 1 || flags.jobs > 256) throw UsageError("-j must be from 1 to 256");
  const eval::CorpusConfig config = ResolveConfig(flags);
  const auto [shard, num_shards] = ResolveShard(flags);
  const fs::path output(flags.output);
  FixRendererThreads();
  InstallStopHandlers();
  eval::PrepareCorpusDirectory(output, config);
  const std::vector<eval::CorpusUnit> all_units = eval::CorpusUnits(config);
  const std::vector<eval::CorpusUnit> units = eval::ShardUnits(all_units, shard, num_shards);
  if (!flags.resume) {
    const std::vector<std::string> started = eval::StartedUnits(output, units);
    if (!started.empty())
      throw InputError(output.string(), fmt::format("already holds {} units of this shard (first: {}); pass --resume to "
                                                    "complete them, or choose another directory",
                                                    started.size(), started.front()));
  }
  const size_t planned = units.size() * eval::PlannedFrames(config);
  LogInfo("generating {} units ({} frames) of {} into {}: shard {} of {}, {} worker{}", units.size(), planned,
          all_units.size(), output.string(), shard, num_shards, flags.jobs, flags.jobs == 1 ? "" : "s");
  const auto start = Clock::now();
  Progress progress(planned);
  Totals totals;
  try {
    if (flags.jobs == 1) {
      eval::UnitGenerator generator(config, output);
      for (const eval::CorpusUnit& unit : units) totals.Add(generator.Generate(unit, &g_stop, [&] { progress.Frame(); }));
    } else {
      RunWorkers(output, units, flags.jobs, progress, totals);
    }
  } catch (const eval::GenerationInterrupted&) {
    progress.Finish();
    throw Error(fmt::format("interrupted after {} frames; every finished frame is kept: rerun with --resume to continue",
                            progress.done()));
  }
  progress.Finish();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const eval::GenerationTimes& t = totals.times;
  const double made = static_cast<double>(totals.frames - totals.reused);
  nlohmann::json summary = {
      {"shard", shard},
      {"num_shards", num_shards},
      {"workers", flags.jobs},
      {"units", totals.units},
      {"frames", totals.frames},
      {"frames_made", totals.frames - totals.reused},
      {"frames_skipped", totals.skipped},
      {"bytes", totals.bytes},
      {"bytes_per_frame", totals.frames ? static_cast<double>(totals.bytes) / static_cast<double>(totals.frames) : 0.0},
      {"wall_s", wall},
      {"frames_per_s", wall > 0 ? made / wall : 0.0},
      {"stage_s", {{"scene", t.scene}, {"simulate", t.simulate}, {"render", t.render}, {"stereo", t.stereo},
                   {"labels", t.labels}, {"egospace", t.egospace}, {"write", t.write}}}};
  AtomicWriteFile(output / "shards" / fmt::format("shard-{:04d}-of-{:04d}.json", shard, num_shards), summary.dump(2) + "\n");
  if (num_shards == 1) eval::IndexCorpus(output);
  const double busy = t.total() > 0 ? t.total() : 1.0;
  std::printf("%zu units, %zu frames (%zu made, %zu kept from before, %zu poses skipped), %.1f MB (%.0f KB per frame)\n",
              totals.units, totals.frames, totals.frames - totals.reused, totals.reused, totals.skipped,
              static_cast<double>(totals.bytes) / 1e6,
              totals.frames ? static_cast<double>(totals.bytes) / 1e3 / static_cast<double>(totals.frames) : 0.0);
  std::printf("%.1f s wall, %.2f frames/s; stages (summed over workers): scene %.1f s, simulate %.1f s, render %.1f s "
              "(%.0f%%), stereo %.1f s (%.0f%%), labels %.1f s (%.0f%%), egospace %.1f s, write %.1f s (%.0f%%)\n",
              wall, wall > 0 ? made / wall : 0.0, t.scene, t.simulate, t.render, 100 * t.render / busy, t.stereo,
              100 * t.stereo / busy, t.labels, 100 * t.labels / busy, t.egospace, t.write, 100 * t.write / busy);
  std::printf("corpus: %s%s\n", output.string().c_str(),
              num_shards == 1 ? "" : " (when every shard is done: futureloc corpus index DIR)");
}

// The hidden worker: unit indices on stdin, "frame" and "done ..." lines on stdout.
void RunWorker(const std::string& output, long parent) {
  // The parent's death (even by SIGKILL) kills the worker at once: every file
  // it writes is atomic, so there is nothing to finish, and no orphan can
  // overlap the run that resumes.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) return;   // it died before the line above
  FixRendererThreads();
  InstallStopHandlers();
  const eval::CorpusConfig config = eval::ReadCorpusDirectoryConfig(output);
  const std::vector<eval::CorpusUnit> units = eval::CorpusUnits(config);
  eval::UnitGenerator generator(config, output);
  char line[64];
  while (std::fgets(line, sizeof(line), stdin) != nullptr) {
    const size_t index = std::strtoull(line, nullptr, 10);
    if (index >= units.size()) throw InternalError(fmt::format("worker: no unit {}", index));
    const eval::UnitReport report = generator.Generate(units[index], &g_stop, [] {
      std::fputs("frame\n", stdout);
      std::fflush(stdout);
    });
    std::fputs(ReportLine(index, report).c_str(), stdout);
    std::fflush(stdout);
  }
}

void RunVerify(const std::string& directory) {
  const eval::VerifyReport report = eval::VerifyCorpus(directory);
  for (const std::string& problem : report.problems) std::fprintf(stderr, "futureloc: %s\n", problem.c_str());
  std::printf("%s: %zu of %zu units complete, %zu frames, %zu files, %.1f MB checked: %s\n", directory.c_str(),
              report.complete_units, report.units, report.frames, report.files, static_cast<double>(report.bytes) / 1e6,
              report.ok() ? "ok" : fmt::format("{} problems", report.problems.size()).c_str());
  if (!report.ok()) throw Error(fmt::format("{}: {} problems (listed above)", directory, report.problems.size()));
}

}  // namespace

void RegisterCorpusCommands(CLI::App& app, Action& action) {
  auto flags = std::make_shared<GenerateFlags>();
  CLI::App* generate = app.add_subcommand("generate", "generate a synthetic training corpus (docs/dataset.md)");
  generate->add_option("--preset", flags->preset, "tiny, demo or paper (default demo; --config values override it)");
  generate->add_option("--config", flags->config, "corpus config, YAML or JSON (`futureloc corpus schema`)");
  generate->add_option("-o,--output", flags->output, "corpus directory")->required();
  generate->add_option("--seed", flags->seed, "corpus seed (overrides the config)")->check(kSeed);
  generate->add_option("--mode", flags->mode, "full (images and features) or features (no images)");
  generate->add_option("--shard", flags->shard, "this shard's index (default: SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX)");
  generate->add_option("--num-shards", flags->num_shards, "number of shards (default: SLURM_ARRAY_TASK_COUNT or FUTURELOC_NUM_SHARDS)");
  generate->add_option("-j,--jobs", flags->jobs, "worker processes")->capture_default_str();
  generate->add_flag("--resume", flags->resume, "complete an interrupted run: keep finished units and frames, redo the rest");
  generate->callback([flags, &action] { action = [flags] { RunGenerate(*flags); }; });

  auto worker_output = std::make_shared<std::string>();
  auto worker_parent = std::make_shared<long>(0);
  CLI::App* worker = app.add_subcommand("generate-worker", "");
  worker->group("");  // hidden: started by generate -j N
  worker->add_option("--output", *worker_output)->required();
  worker->add_option("--parent", *worker_parent)->required();
  worker->callback([worker_output, worker_parent, &action] {
    action = [worker_output, worker_parent] { RunWorker(*worker_output, *worker_parent); };
  });

  CLI::App* corpus = app.add_subcommand("corpus", "check, index and merge corpora; print the config schema");
  corpus->require_subcommand(1);
  auto directory = std::make_shared<std::string>();
  CLI::App* verify = corpus->add_subcommand("verify", "check a corpus's completeness and checksums; name every bad file");
  verify->add_option("directory", *directory, "corpus directory")->required();
  verify->callback([directory, &action] { action = [directory] { RunVerify(*directory); }; });
  CLI::App* index = corpus->add_subcommand("index", "write DIR/manifest.jsonl once every shard is complete");
  index->add_option("directory", *directory, "corpus directory")->required();
  index->callback([directory, &action] {
    action = [directory] { std::printf("%zu frames indexed in %s/manifest.jsonl\n", eval::IndexCorpus(*directory), directory->c_str()); };
  });
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto merged = std::make_shared<std::string>();
  CLI::App* merge = corpus->add_subcommand("merge", "join shards generated into separate directories");
  merge->add_option("inputs", *inputs, "corpus directories of the same config")->required();
  merge->add_option("-o,--output", *merged, "merged corpus directory")->required();
  merge->callback([inputs, merged, &action] {
    action = [inputs, merged] {
      std::vector<fs::path> paths(inputs->begin(), inputs->end());
      const size_t units = eval::MergeCorpora(paths, *merged);
      std::printf("%zu units merged into %s\n", units, merged->c_str());
    };
  });
  CLI::App* schema = corpus->add_subcommand("schema", "print the corpus config's JSON Schema");
  schema->callback([&action] { action = [] { std::printf("%s\n", eval::CorpusConfigSchema().dump(2).c_str()); }; });
  auto preset = std::make_shared<std::string>();
  CLI::App* show = corpus->add_subcommand("preset", "print a preset as a config file to start from");
  show->add_option("name", *preset, "tiny, demo or paper")->required();
  show->callback([preset, &action] {
    action = [preset] { std::printf("%s\n", eval::CorpusPreset(*preset).ToJson().dump(2).c_str()); };
  });
}

}  // namespace futureloc::app
