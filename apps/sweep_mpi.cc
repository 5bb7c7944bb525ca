// The sweep's MPI work queue (apps/sweep_mpi.h). Messages, all on MPI_COMM_WORLD:
//   kAsk     rank r → 0: r has a free slot (no payload);
//   kAssign  0 → r: the index of the run to start, or -1 when no more will come (then r asks no more);
//   kRecord  r → 0: a run r started has ended: "index state exit_code wall_s\n" and the log's tail;
//   kBye     r → 0: r's pool has ended (every record of it sent before).
// Rank 0 answers between the polls of its own pool, so a rank waits at most one poll interval for a run;
// MPI keeps the order of the messages from one rank, so a rank's records arrive before its bye.
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "apps/sweep_mpi.h"
#include "core/error.h"

namespace bagflow::apps {
namespace {

using studies::PoolRunRecord;
using studies::PoolRunState;

enum Tag : int { kAsk = 1, kAssign = 2, kRecord = 3, kBye = 4 };

void Check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw core::RuntimeError(fmt::format("MPI: {} failed (error {})", what, code));
}

// Starts MPI and ends it when it goes out of scope.
class MpiSession {
 public:
  MpiSession() {
    Check(MPI_Init(nullptr, nullptr), "MPI_Init");
    // A stub MPI_Init of another library (MUMPS' sequential one) would leave MPI uninitialised.
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      throw core::RuntimeError(
          "MPI: MPI_Init did not start MPI: another library's MPI_Init (MUMPS' sequential stub) was bound "
          "before libmpi's; libmpi must be linked first (apps/CMakeLists.txt)");
    }
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int Rank() const {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank;
  }
  int Size() const {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
  }
};

std::string Encode(std::size_t index, const PoolRunRecord& r) {
  return fmt::format("{} {} {} {:.17g}\n{}", index, static_cast<int>(r.state), r.exit_code, r.wall_s,
                     r.log_tail);
}

// Rank 0: the queue of its own pool, and the server of the others.
class Server : public studies::PoolQueue {
 public:
  Server(const studies::SweepPlan& plan, std::vector<PoolRunRecord>* records, studies::PoolProgress* progress,
         int ranks)
      : plan_(plan), records_(*records), progress_(*progress), others_(ranks - 1) {
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      if (std::optional<PoolRunRecord> done = studies::ResumedRecord(plan.runs[i], plan.pool)) {
        records_[i] = std::move(*done);
        progress_.Add(records_[i]);
      } else {
        waiting_.push_back(i);
      }
    }
  }

  std::optional<std::size_t> Next() override { return Take(); }
  void Finished(std::size_t index, const PoolRunRecord& record) override {
    records_[index] = record;
    progress_.Add(record);
  }
  void Poll() override {
    int pending = 0;
    MPI_Status status;
    while (true) {
      Check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &pending, &status), "MPI_Iprobe");
      if (!pending) return;
      Serve(status);
    }
  }
  bool AllGone() const { return byes_ == others_; }

 private:
  std::optional<std::size_t> Take() {
    if (Stopping() || waiting_.empty()) return std::nullopt;
    const std::size_t i = waiting_.front();
    waiting_.pop_front();
    return i;
  }
  bool Stopping() const { return plan_.pool.stop_requested && plan_.pool.stop_requested(); }

  void Serve(const MPI_Status& status) {
    int count = 0;
    Check(MPI_Get_count(&status, MPI_CHAR, &count), "MPI_Get_count");
    std::string text(static_cast<std::size_t>(count), '\0');
    Check(MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE),
          "MPI_Recv");
    if (status.MPI_TAG == kAsk) {
      const std::optional<std::size_t> next = Take();
      const long long index = next ? static_cast<long long>(*next) : -1;
      Check(MPI_Send(&index, 1, MPI_LONG_LONG, status.MPI_SOURCE, kAssign, MPI_COMM_WORLD), "MPI_Send");
    } else if (status.MPI_TAG == kRecord) {
      Receive(text);
    } else if (status.MPI_TAG == kBye) {
      ++byes_;
    }
  }

  void Receive(const std::string& text) {
    std::istringstream in(text);
    std::size_t index = 0;
    int state = 0;
    PoolRunRecord r;
    in >> index >> state >> r.exit_code >> r.wall_s;
    if (!in || index >= records_.size())
      throw core::RuntimeError(fmt::format("MPI: a malformed run record '{}'", text.substr(0, 80)));
    in.get();
    r.log_tail.assign(std::istreambuf_iterator<char>(in), {});
    r.name = plan_.runs[index].name;
    r.run_dir = plan_.runs[index].run_dir;
    r.state = static_cast<PoolRunState>(state);
    r.summary = studies::ReadRunSummary(r.run_dir);  // the file the other rank's child wrote
    if (r.state == PoolRunState::kRan && !r.summary) {
      r.state = PoolRunState::kFailed;
      r.log_tail +=
          fmt::format("\nrank 0 cannot read {}/summary.json: is DIR on a shared file system?", r.run_dir);
    }
    Finished(index, r);
  }

  const studies::SweepPlan& plan_;
  std::vector<PoolRunRecord>& records_;
  studies::PoolProgress& progress_;
  std::deque<std::size_t> waiting_;
  int others_ = 0;
  int byes_ = 0;
};

// Every other rank: asks rank 0 for each run and sends back each record.
class Client : public studies::PoolQueue {
 public:
  std::optional<std::size_t> Next() override {
    if (done_) return std::nullopt;
    Check(MPI_Send(nullptr, 0, MPI_CHAR, 0, kAsk, MPI_COMM_WORLD), "MPI_Send");
    long long index = -1;
    Check(MPI_Recv(&index, 1, MPI_LONG_LONG, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    if (index < 0) {
      done_ = true;
      return std::nullopt;
    }
    return static_cast<std::size_t>(index);
  }
  void Finished(std::size_t index, const PoolRunRecord& record) override {
    const std::string text = Encode(index, record);
    Check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kRecord, MPI_COMM_WORLD),
          "MPI_Send");
  }
  void Bye() { Check(MPI_Send(nullptr, 0, MPI_CHAR, 0, kBye, MPI_COMM_WORLD), "MPI_Send"); }

 private:
  bool done_ = false;
};

}  // namespace

bool HasMpi() { return true; }

std::optional<std::vector<PoolRunRecord>> RunPoolOverRanks(const studies::SweepPlan& plan) {
  const MpiSession mpi;
  const int rank = mpi.Rank(), size = mpi.Size();
  if (rank != 0) {
    studies::RunPoolOptions options = plan.pool;
    options.progress = false;  // rank 0 reports every run
    Client client;
    studies::RunPoolFrom(plan.runs, options, &client);
    client.Bye();
    return std::nullopt;
  }
  std::vector<PoolRunRecord> records(plan.runs.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    records[i].name = plan.runs[i].name;
    records[i].run_dir = plan.runs[i].run_dir;
  }
  studies::PoolProgress progress(plan.runs.size(), plan.pool.progress);
  Server server(plan, &records, &progress, size);
  if (plan.pool.progress)
    std::fprintf(stderr, "MPI: %d ranks, %d runs at a time each\n", size, plan.pool.jobs);
  studies::RunPoolFrom(plan.runs, plan.pool, &server);  // its own records reach `records` via Finished
  while (!server.AllGone()) {                           // the other ranks finish their runs
    server.Poll();
    std::this_thread::sleep_for(std::chrono::duration<double>(plan.pool.poll_interval_s));
  }
  return records;
}

}  // namespace bagflow::apps
