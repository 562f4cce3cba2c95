// `ncslam bench`: the paper's tables reproduced in one command (docs/BENCHMARKS.md). The suite
// (pipeline/bench_suite.h) is a list of jobs, one method on one sequence; this file runs them as
// child processes of this program (`ncslam bench ... --job ID`, --jobs at a time), or writes
// those command lines for another scheduler (--emit-jobs), and builds the report from the
// finished runs (pipeline/bench_report.h).
#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "apps/commands.h"
#include "apps/progress_bar.h"
#include "ncslam/io/matrix_text.h"
#include "ncslam/pipeline/bench_report.h"
#include "ncslam/pipeline/bench_runner.h"
#include "ncslam/pipeline/bench_suite.h"

extern char** environ;

namespace ncslam::apps {
namespace fs = std::filesystem;
namespace {

struct BenchArgs {
  std::string suite = "quick";
  std::string out = "runs/bench";
  int jobs = 1;
  int frames = 0;
  std::vector<unsigned> seeds;
  std::string job;
  std::string emit_jobs;
  std::string collect;
  bool resume = false;
};

BenchSuite SuiteOf(const BenchArgs& a) {
  return MakeBenchSuite(a.suite, a.frames > 0 ? std::optional<int>(a.frames) : std::nullopt,
                        a.seeds);
}

fs::path SelfPath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("bench: cannot find this program (/proc/self/exe)");
  return self;
}

// The output of a command (first line), or "" when it fails.
std::string CommandOutput(const std::string& command) {
  std::string text;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buffer[512];
    if (fgets(buffer, sizeof buffer, p)) text = buffer;
    pclose(p);
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

std::string Machine() {
  std::string cpu =
      CommandOutput("sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1");
  const std::string memory =
      CommandOutput("sed -n 's/^MemTotal:[[:space:]]*\\([0-9]*\\) kB/\\1/p' /proc/meminfo");
  utsname u{};
  uname(&u);
  return fmt::format("{}, {} cores, {:.0f} GiB, {} {}", cpu.empty() ? "unknown CPU" : cpu,
                     sysconf(_SC_NPROCESSORS_ONLN),
                     memory.empty() ? 0.0 : std::stod(memory) / (1024.0 * 1024.0), u.sysname,
                     u.release);
}

std::string Quoted(const std::string& s) {
  if (s.find_first_of(" \t'\"\\$`!*?;&|<>()") == std::string::npos && !s.empty()) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The self-contained command line of one job (absolute paths: runnable from anywhere).
std::vector<std::string> JobCommand(const BenchArgs& a, const fs::path& out,
                                    const std::string& id) {
  std::vector<std::string> argv = {SelfPath().string(),        "bench", "--suite", a.suite, "--out",
                                   fs::absolute(out).string(), "--job", id};
  if (a.frames > 0) argv.insert(argv.end(), {"--frames", std::to_string(a.frames)});
  for (unsigned s : a.seeds) argv.insert(argv.end(), {"--seed", std::to_string(s)});
  return argv;
}

std::string Join(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& s : argv) line += (line.empty() ? "" : " ") + Quoted(s);
  return line;
}

void WriteSuiteYaml(const BenchArgs& a, const fs::path& out, const BenchSuite& suite) {
  std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  std::string seeds;
  std::set<unsigned> distinct;
  std::set<int> frames;
  for (const BenchJob& j : suite.jobs)
    distinct.insert(j.sequence.seed), frames.insert(j.sequence.frames);
  for (unsigned s : distinct) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
#ifdef NCSLAM_SOURCE_DIR
  const std::string revision = CommandOutput("git -C " + Quoted(NCSLAM_SOURCE_DIR) +
                                             " describe --always --dirty 2>/dev/null");
#else
  const std::string revision;
#endif
  std::ostringstream y;
  y << "suite: " << suite.name << "\nseeds: [" << seeds << "]\nframes: " << *frames.begin()
    << "\njobs: " << suite.jobs.size() << "\nmethods: [";
  for (size_t i = 0; i < suite.methods.size(); ++i) y << (i ? ", " : "") << suite.methods[i];
  y << "]\nrevision: " << (revision.empty() ? "unknown (not run from a git checkout)" : revision)
    << "\ndate: " << date << "\nmachine: \"" << Machine() << "\"\nparallel_jobs: " << a.jobs
    << "\ncommand: \"" << Join(JobCommand(a, out, "ID"))
    << "\"  # one job; --collect builds the report\n"
    << "config: default (ncslam track --print-config); methods add the flags of "
       "docs/BENCHMARKS.md\n";
  fs::create_directories(out);
  io::WriteTextFile(out / "suite.yaml", y.str());
}

std::vector<std::string> JobIds(const BenchSuite& suite) {
  std::vector<std::string> ids;
  for (const BenchJob& j : suite.jobs) ids.push_back(j.Id());
  return ids;
}

// Starts one job as a child process, its output in the run directory's log.txt.
pid_t StartJob(const std::vector<std::string>& argv, const fs::path& log) {
  fs::create_directories(log.parent_path());
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> args;
  for (const std::string& s : argv) args.push_back(const_cast<char*>(s.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw std::runtime_error("bench: cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

// For --collect: the suite, frames and seeds the directory was run with (its suite.yaml), where
// the command line does not give them, so that the report expects the jobs that were run.
void FillFromSuiteYaml(BenchArgs& a) {
  std::ifstream in(fs::path(a.collect) / "suite.yaml");
  for (std::string line; std::getline(in, line);) {
    const auto value = [&](const std::string& key) {
      return line.rfind(key, 0) == 0 ? line.substr(key.size()) : std::string();
    };
    if (const std::string v = value("suite: "); !v.empty()) a.suite = v;
    if (const std::string v = value("frames: "); !v.empty() && a.frames == 0) {
      a.frames = std::stoi(v);
    }
    if (const std::string v = value("seeds: ["); !v.empty() && a.seeds.empty()) {
      std::istringstream list(v);
      for (std::string seed; std::getline(list, seed, ',');) {
        if (seed.find_first_of("0123456789") != std::string::npos)
          a.seeds.push_back(std::stoul(seed));
      }
    }
  }
}

void RunSuite(const BenchArgs& a) {
  const fs::path out = a.out;
  const BenchSuite suite = SuiteOf(a);
  WriteSuiteYaml(a, out, suite);
  // The sequences first, one at a time (the renderer uses every core).
  std::vector<BenchSequence> sequences;
  std::set<std::string> seen;
  for (const BenchJob& j : suite.jobs) {
    if (seen.insert(j.sequence.Id()).second) sequences.push_back(j.sequence);
  }
  {
    ProgressBar bar("bench: sequences");
    for (size_t i = 0; i < sequences.size(); ++i) {
      EnsureBenchSequence(out, sequences[i]);
      bar.Update(static_cast<int>(i + 1), static_cast<int>(sequences.size()));
    }
    bar.Finish();
  }
  std::vector<const BenchJob*> todo;
  for (const BenchJob& j : suite.jobs) {
    if (a.resume && fs::is_regular_file(BenchRunDir(out, j) / kBenchResultFile)) continue;
    todo.push_back(&j);
  }
  std::map<pid_t, const BenchJob*> running;
  std::vector<std::string> failed;
  size_t next = 0, finished = 0;
  ProgressBar bar(fmt::format("bench: {} jobs, {} at a time", todo.size(), a.jobs));
  while (finished < todo.size()) {
    while (next < todo.size() && static_cast<int>(running.size()) < a.jobs) {
      const BenchJob* j = todo[next++];
      running[StartJob(JobCommand(a, out, j->Id()), BenchRunDir(out, *j) / "log.txt")] = j;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const bool ok = WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 2) &&
                    fs::is_regular_file(BenchRunDir(out, *it->second) / kBenchResultFile);
    if (!ok) failed.push_back(it->second->Id());
    running.erase(it);
    bar.Update(static_cast<int>(++finished), static_cast<int>(todo.size()));
  }
  bar.Finish();
  WriteBenchReport(out, JobIds(suite));
  std::cout << fmt::format("ncslam bench: {} of {} jobs ran; report: {}\n",
                           todo.size() - failed.size(), todo.size(), (out / "report.md").string());
  if (!failed.empty()) {
    std::cerr << fmt::format(
        "ncslam bench: error: {} job(s) failed (their logs: {}/runs/<id>/log.txt); "
        "the first: {}\n",
        failed.size(), out.string(), failed.front());
    throw CLI::RuntimeError(1);
  }
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand(
      "bench",
      "Reproduce the paper's tables in one command: generate (or reuse) the suite's sequences, "
      "run ncslam, its ablations and OpenCV's RGB-D odometry on each, score them with `ncslam "
      "eval` and write DIR/report.md and DIR/plots/ (docs/BENCHMARKS.md).\n"
      "Examples: ncslam bench --suite quick --out runs/bench_quick --jobs 2\n"
      "          ncslam bench --suite paper --out runs/paper --emit-jobs jobs.txt   (then run "
      "the lines, e.g. with GNU parallel, and: ncslam bench --suite paper --collect runs/paper)");
  cmd->add_option("--suite", a->suite,
                  "quick (4 sequences x 100 frames, under 5 minutes on 2 cores) or paper (3 "
                  "targets x 4 conditions x seeds 1-3, 300 frames, and the timing runs)")
      ->check(CLI::IsMember({"quick", "paper"}))
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Directory for the sequences, runs and report")
      ->capture_default_str();
  cmd->add_option("--jobs", a->jobs, "Jobs run at once (processes)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--frames", a->frames,
                  "Frames per sequence instead of the suite's (e.g. 8 for a smoke test)")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--seed", a->seeds, "Seeds instead of the suite's (repeat the option)");
  cmd->add_option("--job", a->job, "Run this one job (an id of --emit-jobs) and exit");
  cmd->add_option("--emit-jobs", a->emit_jobs,
                  "Write one self-contained command per job to FILE (for GNU parallel or a "
                  "Slurm array) and exit; build the report afterwards with --collect");
  cmd->add_option("--collect", a->collect,
                  "Build DIR/report.md from the finished runs in DIR and exit");
  cmd->add_flag("--resume", a->resume, "Skip jobs whose result.yaml exists already");
  cmd->callback([a] {
    if (!a->job.empty()) {
      const BenchSuite suite = SuiteOf(*a);
      const BenchJob& job = FindBenchJob(suite, a->job);
      std::cout << "ncslam bench: job " << job.Id() << "\n";
      ProgressBar bar("track " + job.Id());
      RunBenchJob(a->out, job, [&bar](int done, int total) { bar.Update(done, total); });
      bar.Finish();
      return;
    }
    if (!a->emit_jobs.empty()) {
      const BenchSuite suite = SuiteOf(*a);
      WriteSuiteYaml(*a, a->out, suite);
      std::string lines;
      for (const BenchJob& j : suite.jobs) lines += Join(JobCommand(*a, a->out, j.Id())) + "\n";
      io::WriteTextFile(a->emit_jobs, lines);
      std::cout << fmt::format(
          "ncslam bench: {} job commands in {}; run them (e.g. `parallel -j 2 < {}`), then "
          "`ncslam bench --suite {} --collect {}`\n",
          suite.jobs.size(), a->emit_jobs, a->emit_jobs, a->suite, a->out);
      return;
    }
    if (!a->collect.empty()) {
      a->out = a->collect;
      FillFromSuiteYaml(*a);
      WriteBenchReport(a->collect, JobIds(SuiteOf(*a)));
      std::cout << "ncslam bench: report: " << (fs::path(a->collect) / "report.md").string()
                << "\n";
      return;
    }
    RunSuite(*a);
  });
}

}  // namespace ncslam::apps
