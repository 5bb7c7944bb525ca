#include "studies/run_pool.h"

#include <algorithm>
#include <chrono>
#include <cmath>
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

std::optional<co_sim::RunResult> ReadSummaryFile(const std::string& run_dir) {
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

void WriteFailure(const std::string& run_dir, int exit_code) {
  std::ofstream(fs::path(run_dir) / kFailureFile, std::ios::trunc) << "exit_code " << exit_code << "\n";
}

// The exit code in a run directory's failure.txt, nullopt without one.
std::optional<int> ReadFailure(const std::string& run_dir) {
  std::ifstream in(fs::path(run_dir) / kFailureFile);
  std::string word;
  int code = 0;
  if (in >> word >> code && word == "exit_code") return code;
  return std::nullopt;
}

bool Finished(const co_sim::RunResult& summary) {
  return summary.status == co_sim::RunStatus::kCompleted || summary.status == co_sim::RunStatus::kGridlock;
}

void CheckRunList(const std::vector<PoolRun>& runs) {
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

// The runs in flight, stepped until the queue has no more and they ended, or until stopped.
class Pool {
 public:
  Pool(const std::vector<PoolRun>& runs, const RunPoolOptions& options, PoolQueue* queue)
      : runs_(runs), options_(options), queue_(*queue), records_(runs.size()) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      records_[i].name = runs[i].name;
      records_[i].run_dir = runs[i].run_dir;
    }
  }

  std::vector<PoolRunRecord> Run() {
    while (true) {
      queue_.Poll();
      if (!stopping_ && options_.stop_requested && options_.stop_requested()) Stop();
      while (!stopping_ && more_ && static_cast<int>(running_.size()) < options_.jobs) {
        const std::optional<std::size_t> next = queue_.Next();
        if (!next) {
          more_ = false;
          break;
        }
        BAGFLOW_ASSERT(*next < runs_.size(), "the queue handed out run {} of {}", *next, runs_.size());
        Start(*next);
      }
      if ((stopping_ || !more_) && running_.empty()) break;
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

  void Start(std::size_t i) {
    const PoolRun& run = runs_[i];
    std::error_code ec;
    fs::create_directories(run.run_dir, ec);
    fs::remove(fs::path(run.run_dir) / co_sim::kSummaryFile, ec);  // no stale summary for a crash to leave
    fs::remove(fs::path(run.run_dir) / kFailureFile, ec);
    core::ProcessOptions process;
    process.argv = run.argv;
    process.output_path = (fs::path(run.run_dir) / kRunLogFile).string();
    try {
      running_.push_back({i, core::SpawnProcess(process), Clock::now()});
    } catch (const core::RuntimeError& e) {
      records_[i].state = PoolRunState::kFailed;
      records_[i].exit_code = -1;
      records_[i].log_tail = e.what();
      WriteFailure(run.run_dir, -1);
      queue_.Finished(i, records_[i]);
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
    r.summary = ReadSummaryFile(runs_[i].run_dir);
    if (done.ok() && r.summary) {
      r.state = PoolRunState::kRan;
    } else {
      r.state = stopping_ ? PoolRunState::kInterrupted : PoolRunState::kFailed;
      r.log_tail = core::FileTail((fs::path(runs_[i].run_dir) / kRunLogFile).string(), 1000);
      if (r.state == PoolRunState::kFailed) WriteFailure(runs_[i].run_dir, r.exit_code);
    }
    queue_.Finished(i, r);
  }

  void Stop() {
    stopping_ = true;
    for (const Running& r : running_) r.child.Signal(SIGTERM);
    if (options_.progress)
      std::fprintf(stderr, "stop requested: %zu runs finishing, no more started\n", running_.size());
  }

  const std::vector<PoolRun>& runs_;
  const RunPoolOptions& options_;
  PoolQueue& queue_;
  std::vector<PoolRunRecord> records_;
  std::vector<Running> running_;
  bool stopping_ = false;
  bool more_ = true;
};

// The local pool's queue: the runs not resumed, in order; progress for every record.
class InOrderQueue : public PoolQueue {
 public:
  InOrderQueue(std::deque<std::size_t> waiting, PoolProgress* progress)
      : waiting_(std::move(waiting)), progress_(*progress) {}
  std::optional<std::size_t> Next() override {
    if (waiting_.empty()) return std::nullopt;
    const std::size_t i = waiting_.front();
    waiting_.pop_front();
    return i;
  }
  void Finished(std::size_t, const PoolRunRecord& record) override { progress_.Add(record); }

 private:
  std::deque<std::size_t> waiting_;
  PoolProgress& progress_;
};

std::string Duration(double s) {
  const long total = std::lround(std::max(0.0, s));
  if (total >= 3600) return fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
  if (total >= 60) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}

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

std::optional<co_sim::RunResult> ReadRunSummary(const std::string& run_dir) {
  return ReadSummaryFile(run_dir);
}

void CheckPoolRuns(const std::vector<PoolRun>& runs, const RunPoolOptions& options) {
  if (const std::string error = options.Validate(); !error.empty()) throw core::InputError("run pool", error);
  CheckRunList(runs);
}

std::optional<PoolRunRecord> ResumedRecord(const PoolRun& run, const RunPoolOptions& options) {
  if (!options.resume) return std::nullopt;
  PoolRunRecord r;
  r.name = run.name;
  r.run_dir = run.run_dir;
  r.summary = ReadSummaryFile(run.run_dir);
  if (r.summary && Finished(*r.summary)) {
    r.state = PoolRunState::kResumed;
    return r;
  }
  if (const std::optional<int> code = ReadFailure(run.run_dir); code && !options.retry_failed) {
    r.state = PoolRunState::kFailed;
    r.exit_code = *code;
    r.log_tail = core::FileTail((fs::path(run.run_dir) / kRunLogFile).string(), 1000);
    return r;
  }
  return std::nullopt;
}

std::vector<PoolRunRecord> RunPool(const std::vector<PoolRun>& runs, const RunPoolOptions& options) {
  CheckPoolRuns(runs, options);
  PoolProgress progress(runs.size(), options.progress);
  std::vector<std::optional<PoolRunRecord>> resumed(runs.size());
  std::deque<std::size_t> waiting;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    resumed[i] = ResumedRecord(runs[i], options);
    if (resumed[i]) {
      progress.Add(*resumed[i]);
    } else {
      waiting.push_back(i);
    }
  }
  InOrderQueue queue(std::move(waiting), &progress);
  std::vector<PoolRunRecord> records = Pool(runs, options, &queue).Run();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (resumed[i]) records[i] = std::move(*resumed[i]);
  }
  return records;
}

std::vector<PoolRunRecord> RunPoolFrom(const std::vector<PoolRun>& runs, const RunPoolOptions& options,
                                       PoolQueue* queue) {
  CheckPoolRuns(runs, options);
  BAGFLOW_ASSERT(queue != nullptr, "RunPoolFrom needs a queue");
  return Pool(runs, options, queue).Run();
}

PoolProgress::PoolProgress(std::size_t total, bool print)
    : total_(total), print_(print), start_(Clock::now()) {}

void PoolProgress::Add(const PoolRunRecord& record) {
  ++done_;
  ran_ += record.state == PoolRunState::kRan || record.state == PoolRunState::kFailed;
  failed_ += record.state == PoolRunState::kFailed;
  if (!print_) return;
  std::string eta;
  if (ran_ > 0 && done_ < total_) {
    const double per_run_s = std::chrono::duration<double>(Clock::now() - start_).count() / ran_;
    eta = fmt::format(", ETA {}", Duration(per_run_s * static_cast<double>(total_ - done_)));
  }
  std::fprintf(stderr, "[%zu/%zu] %s: %s; %zu failed%s\n", done_, total_, record.name.c_str(),
               Describe(record).c_str(), failed_, eta.c_str());
  std::fflush(stderr);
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
