#include "studies/run_pool.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "co_sim/outputs.h"
#include "core/error.h"
#include "core/process.h"

namespace bagflow::studies {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::optional<co_sim::RunResult> ReadSummary(const std::string& run_dir) {
  const fs::path path = fs::path(run_dir) / co_sim::kSummaryFile;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  try {
    return co_sim::ParseSummaryJson(text.str(), path.string());
  } catch (const core::InputError&) {
    return std::nullopt;  // a torn or foreign file: the run is done again
  }
}

bool Finished(const co_sim::RunResult& summary) {
  return summary.status == co_sim::RunStatus::kCompleted || summary.status == co_sim::RunStatus::kGridlock;
}

void CheckRuns(const std::vector<PoolRun>& runs) {
  std::set<std::string> names, dirs;
  for (const PoolRun& r : runs) {
    if (r.argv.empty())
      throw core::InputError("run pool", fmt::format("run '{}': empty argument vector", r.name));
    if (r.run_dir.empty())
      throw core::InputError("run pool", fmt::format("run '{}': no run directory", r.name));
    if (!names.insert(r.name).second)
      throw core::InputError("run pool", fmt::format("run name '{}' is given twice", r.name));
    if (!dirs.insert(fs::weakly_canonical(r.run_dir).string()).second)
      throw core::InputError("run pool", fmt::format("run directory '{}' is given twice", r.run_dir));
  }
}

std::string Describe(const PoolRunRecord& r) {
  std::string what = ToString(r.state);
  if (r.summary)
    what += fmt::format(", {}, on time {:.1f} %", co_sim::ToString(r.summary->status),
                        100.0 * r.summary->kpi.on_time_share);
  if (r.state == PoolRunState::kFailed) what += fmt::format(", exit code {}", r.exit_code);
  return what;
}

// The runs in flight and what is left, stepped until everything is done or stopped.
class Pool {
 public:
  Pool(const std::vector<PoolRun>& runs, const RunPoolOptions& options)
      : runs_(runs), options_(options), records_(runs.size()) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      records_[i].name = runs[i].name;
      records_[i].run_dir = runs[i].run_dir;
    }
  }

  std::vector<PoolRunRecord> Run() {
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      if (options_.resume) {
        if (std::optional<co_sim::RunResult> s = ReadSummary(runs_[i].run_dir); s && Finished(*s)) {
          records_[i].state = PoolRunState::kResumed;
          records_[i].summary = std::move(s);
          Report(i);
          continue;
        }
      }
      waiting_.push_back(i);
    }
    while (!waiting_.empty() || !running_.empty()) {
      if (!stopping_ && options_.stop_requested && options_.stop_requested()) Stop();
      while (!stopping_ && !waiting_.empty() && static_cast<int>(running_.size()) < options_.jobs) Start();
      if (Reap() == 0) std::this_thread::sleep_for(std::chrono::duration<double>(options_.poll_interval_s));
    }
    return std::move(records_);
  }

 private:
  struct Running {
    std::size_t index = 0;
    core::ChildProcess child;
    Clock::time_point started;
  };

  void Start() {
    const std::size_t i = waiting_.front();
    waiting_.pop_front();
    const PoolRun& run = runs_[i];
    std::error_code ec;
    fs::create_directories(run.run_dir, ec);
    fs::remove(fs::path(run.run_dir) / co_sim::kSummaryFile, ec);  // no stale summary for a crash to leave
    core::ProcessOptions process;
    process.argv = run.argv;
    process.output_path = (fs::path(run.run_dir) / kRunLogFile).string();
    try {
      running_.push_back({i, core::SpawnProcess(process), Clock::now()});
    } catch (const core::RuntimeError& e) {
      records_[i].state = PoolRunState::kFailed;
      records_[i].exit_code = -1;
      records_[i].log_tail = e.what();
      Report(i);
    }
  }

  // Children that ended are recorded; returns how many.
  int Reap() {
    int reaped = 0;
    for (auto it = running_.begin(); it != running_.end();) {
      const std::optional<core::ProcessResult> done = it->child.Poll();
      if (!done) {
        ++it;
        continue;
      }
      Record(it->index, *done, std::chrono::duration<double>(Clock::now() - it->started).count());
      it = running_.erase(it);
      ++reaped;
    }
    return reaped;
  }

  void Record(std::size_t i, const core::ProcessResult& done, double wall_s) {
    PoolRunRecord& r = records_[i];
    r.exit_code = done.exit_code;
    r.wall_s = wall_s;
    r.summary = ReadSummary(runs_[i].run_dir);
    if (done.ok() && r.summary) {
      r.state = PoolRunState::kRan;
    } else {
      r.state = stopping_ ? PoolRunState::kInterrupted : PoolRunState::kFailed;
      r.log_tail = core::FileTail((fs::path(runs_[i].run_dir) / kRunLogFile).string(), 1000);
    }
    Report(i);
  }

  void Stop() {
    stopping_ = true;
    for (const Running& r : running_) r.child.Signal(SIGTERM);
    if (options_.progress) {
      std::fprintf(stderr, "stop requested: %zu runs finishing, %zu not started\n", running_.size(),
                   waiting_.size());
    }
    waiting_.clear();  // their records stay kNotStarted
  }

  void Report(std::size_t i) {
    ++done_;
    if (!options_.progress) return;
    std::fprintf(stderr, "[%zu/%zu] %s: %s\n", done_, runs_.size(), records_[i].name.c_str(),
                 Describe(records_[i]).c_str());
    std::fflush(stderr);
  }

  const std::vector<PoolRun>& runs_;
  const RunPoolOptions& options_;
  std::vector<PoolRunRecord> records_;
  std::deque<std::size_t> waiting_;
  std::vector<Running> running_;
  bool stopping_ = false;
  std::size_t done_ = 0;
};

}  // namespace

const char* ToString(PoolRunState state) {
  switch (state) {
    case PoolRunState::kRan:
      return "ran";
    case PoolRunState::kResumed:
      return "resumed";
    case PoolRunState::kFailed:
      return "failed";
    case PoolRunState::kInterrupted:
      return "interrupted";
    case PoolRunState::kNotStarted:
      return "not started";
  }
  return "?";
}

std::string RunPoolOptions::Validate() const {
  if (jobs < 1 || jobs > 256) return fmt::format("--jobs {} must be in [1, 256]", jobs);
  if (!(poll_interval_s > 0)) return fmt::format("poll_interval_s {} must be > 0", poll_interval_s);
  return "";
}

std::vector<PoolRunRecord> RunPool(const std::vector<PoolRun>& runs, const RunPoolOptions& options) {
  if (const std::string error = options.Validate(); !error.empty()) throw core::InputError("run pool", error);
  CheckRuns(runs);
  return Pool(runs, options).Run();
}

std::string PoolRecordsCsv(const std::vector<PoolRunRecord>& records) {
  std::string csv = "name,state,exit_code,status,wall_s,run_dir,log_tail\n";
  for (const PoolRunRecord& r : records) {
    std::string last_line = r.log_tail;
    while (!last_line.empty() && (last_line.back() == '\n' || last_line.back() == '\r')) last_line.pop_back();
    if (const std::size_t nl = last_line.rfind('\n'); nl != std::string::npos)
      last_line = last_line.substr(nl + 1);
    csv +=
        fmt::format("{},{},{},{},{},{},{}\n", core::CsvField(r.name), core::CsvField(ToString(r.state)),
                    r.exit_code, r.summary ? std::string(co_sim::ToString(r.summary->status)) : std::string(),
                    core::CsvNumber(r.wall_s), core::CsvField(r.run_dir), core::CsvField(last_line));
  }
  return csv;
}

}  // namespace bagflow::studies
