#include "sumo_bridge/sumo_session.h"

#include <unistd.h>
#include <chrono>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>

#include <fmt/format.h>
#include <libsumo/libsumo.h>

#include "core/error.h"
#include "core/log.h"
#include "sumo_bridge/libsumo_call.h"

namespace bagflow::sumo_bridge {
namespace {

using internal::Ask;
using internal::Must;

// libsumo holds one simulation per process: this is the guard for it.
std::atomic<bool> g_session_open{false};

// Sends everything written to stderr (SUMO's MsgHandler writes its errors there) into a temporary file for as
// long as it lives, so that a failed start can be reported with SUMO's own words.
class StderrCapture {
 public:
  StderrCapture() {
    char path[] = "/tmp/bagflow-sumo-stderr-XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) return;
    path_ = path;
    std::cerr.flush();
    std::fflush(stderr);
    saved_ = dup(STDERR_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;
  ~StderrCapture() { Finish(); }

  /// Restores stderr and returns what was captured (once; later calls return "").
  std::string Finish() {
    if (saved_ < 0) return "";
    std::cerr.flush();
    std::fflush(stderr);
    dup2(saved_, STDERR_FILENO);
    close(saved_);
    saved_ = -1;
    std::ifstream in(path_, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::remove(path_.c_str());
    return text;
  }

 private:
  std::string path_;
  int saved_ = -1;
};

std::string Trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
  return text;
}

std::vector<std::string> CommandLine(const SumoSessionOptions& options) {
  std::vector<std::string> command = {"sumo", "-c", options.config_path, "--no-step-log"};
  if (options.no_warnings) command.push_back("--no-warnings");
  if (options.seed) {
    command.push_back("--seed");
    command.push_back(std::to_string(*options.seed));
  }
  command.insert(command.end(), options.extra_args.begin(), options.extra_args.end());
  return command;
}

bool IsInternal(const std::string& id) { return !id.empty() && id.front() == ':'; }

}  // namespace

std::string SumoSessionOptions::Validate() const {
  if (config_path.empty()) return "config_path must be given";
  if (sumo_home.empty()) return "sumo_home must not be empty";
  return "";
}

SumoSession SumoSession::Start(const SumoSessionOptions& options) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw core::InputError("SumoSession options", problem);
  }
  bool expected = false;
  if (!g_session_open.compare_exchange_strong(expected, true)) {
    throw core::RuntimeError(
        "a SumoSession is already open: libsumo runs one simulation per process; close the open one first");
  }
  setenv("SUMO_HOME", options.sumo_home.c_str(), /*overwrite=*/0);
  StderrCapture capture;
  std::string failure;
  try {
    const SumoResult<> started = Ask("start", [&] { libsumo::Simulation::start(CommandLine(options)); });
    if (!started.ok()) failure = started.message;
  } catch (const std::exception& e) {  // a fatal error, or SUMO's own
    failure = e.what();
  }
  const std::string output = Trimmed(capture.Finish());
  if (!failure.empty()) {
    g_session_open = false;
    throw core::RuntimeError(fmt::format("SUMO failed to start with '{}': {}{}{}", options.config_path,
                                         failure, output.empty() ? "" : "\n", output));
  }
  if (!output.empty()) std::cerr << output << '\n';  // SUMO's messages, passed on
  SumoSession session;
  session.open_ = true;
  session.time_s_ = Must("getTime", [] { return libsumo::Simulation::getTime(); });
  session.step_length_s_ = Must("getDeltaT", [] { return libsumo::Simulation::getDeltaT(); });
  return session;
}

SumoSession::SumoSession(SumoSession&& other) noexcept
    : open_(std::exchange(other.open_, false)),
      time_s_(other.time_s_),
      step_length_s_(other.step_length_s_) {}

SumoSession& SumoSession::operator=(SumoSession&& other) noexcept {
  if (this != &other) {
    Close();
    open_ = std::exchange(other.open_, false);
    time_s_ = other.time_s_;
    step_length_s_ = other.step_length_s_;
  }
  return *this;
}

SumoSession::~SumoSession() { Close(); }

bool SumoSession::AnyOpen() { return g_session_open; }

void SumoSession::RequireOpen(const char* what) const {
  if (!open_) throw core::RuntimeError(fmt::format("SumoSession::{}: the session is closed", what));
}

void SumoSession::Step() { Advance(0.0); }

void SumoSession::StepTo(double time_s) {
  if (time_s > time_s_) Advance(time_s);
}

void SumoSession::Advance(double target_s) {
  RequireOpen("Step");
  const auto started = std::chrono::steady_clock::now();
  const std::string what = fmt::format("step at t = {} s", time_s_);
  SumoResult<> stepped;
  try {
    stepped = Ask(what, [&] { libsumo::Simulation::step(target_s); });  // 0: one step
  } catch (const core::RuntimeError&) {
    Close();  // a fatal error: SUMO cannot continue
    throw;
  }
  if (!stepped.ok()) throw core::RuntimeError(fmt::format("SUMO {}: {}", what, stepped.message));
  step_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  time_s_ = Must("getTime", [] { return libsumo::Simulation::getTime(); });
}

void SumoSession::Close() {
  if (!open_) return;
  open_ = false;
  try {
    const SumoResult<> closed = Ask("close", [] { libsumo::Simulation::close(); });
    if (!closed.ok()) core::Log(core::LogLevel::kWarning, "closing SUMO: {}", closed.message);
  } catch (const std::exception& e) {  // a fatal error: the session is closed all the same
    core::Log(core::LogLevel::kWarning, "closing SUMO: {}", e.what());
  }
  g_session_open = false;
}

std::vector<std::string> SumoSession::EdgeIds(bool include_internal) const {
  RequireOpen("EdgeIds");
  std::vector<std::string> ids = Must("Edge::getIDList", [] { return libsumo::Edge::getIDList(); });
  if (!include_internal) std::erase_if(ids, IsInternal);
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<SumoConnection> SumoSession::Connections() const {
  RequireOpen("Connections");
  return Must("lane links", [] {
    std::set<SumoConnection> connections;
    for (const std::string& lane : libsumo::Lane::getIDList()) {
      if (IsInternal(lane)) continue;
      const std::string from_edge = libsumo::Lane::getEdgeID(lane);
      for (const libsumo::TraCIConnection& link : libsumo::Lane::getLinks(lane)) {
        const std::string to_edge = libsumo::Lane::getEdgeID(link.approachedLane);
        if (!IsInternal(to_edge)) connections.insert({from_edge, to_edge});
      }
    }
    return std::vector<SumoConnection>(connections.begin(), connections.end());
  });
}

int SumoSession::VehicleCount() const {
  RequireOpen("VehicleCount");
  return Must("Vehicle::getIDCount", [] { return libsumo::Vehicle::getIDCount(); });
}

SumoResult<double> SumoSession::EdgeLength(const std::string& edge_id) const {
  RequireOpen("EdgeLength");
  return Ask("edge length", [&] {
    libsumo::Edge::getLaneNumber(edge_id);  // refuses an unknown edge by its own id
    return libsumo::Lane::getLength(edge_id + "_0");
  });
}

std::vector<std::string> SumoSession::ParkingAreaIds() const {
  RequireOpen("ParkingAreaIds");
  std::vector<std::string> ids =
      Must("ParkingArea::getIDList", [] { return libsumo::ParkingArea::getIDList(); });
  std::sort(ids.begin(), ids.end());
  return ids;
}

SumoResult<int> SumoSession::ParkingAreaCapacity(const std::string& parking_area_id) const {
  RequireOpen("ParkingAreaCapacity");
  return Ask("parking area capacity", [&] {
    return std::stoi(libsumo::Simulation::getParameter(parking_area_id, "parkingArea.capacity"));
  });
}

}  // namespace bagflow::sumo_bridge
