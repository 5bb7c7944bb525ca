#pragma once
/// \file
/// An RAII session around libsumo, SUMO's in-process simulation. libsumo is a process-wide singleton (one
/// simulation per process, not thread-safe), so at most one SumoSession is open at a time; a second Start
/// throws. libsumo's exceptions stop in sumo_bridge (libsumo_call.h): a refused query becomes a SumoStatus
/// value (sumo_result.h); a failed start or step, or a fatal error, a core::RuntimeError. No libsumo type
/// appears in this header.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sumo_bridge/sumo_result.h"

namespace bagflow::sumo_bridge {

/// How to start SUMO.
struct SumoSessionOptions {
  std::string config_path;                    ///< the .sumocfg (e.g. ExportResult::config_path)
  std::vector<std::string> extra_args;        ///< appended to SUMO's command line verbatim
  std::optional<int> seed;                    ///< --seed; SUMO's default seed when absent
  bool no_warnings = true;                    ///< --no-warnings
  std::string sumo_home = "/usr/share/sumo";  ///< SUMO_HOME, set for this process when not already set

  /// "" when valid, else the first rule broken.
  std::string Validate() const;
};

/// A connection between two normal (non-internal) edges, as SUMO has loaded it.
struct SumoConnection {
  std::string from_edge;
  std::string to_edge;
  bool operator==(const SumoConnection&) const = default;
  auto operator<=>(const SumoConnection&) const = default;
};

class SumoSession {
 public:
  /// Starts SUMO with ["sumo", "-c", config, "--no-step-log", ("--no-warnings"), ("--seed", n), extra...].
  /// Throws core::InputError for invalid options and core::RuntimeError when another session is open or SUMO
  /// fails to start; the message includes SUMO's own error output.
  static SumoSession Start(const SumoSessionOptions& options);

  SumoSession(SumoSession&& other) noexcept;
  SumoSession& operator=(SumoSession&& other) noexcept;
  SumoSession(const SumoSession&) = delete;
  SumoSession& operator=(const SumoSession&) = delete;
  /// Closes the simulation if still open.
  ~SumoSession();

  /// True from Start until Close (or a fatal error).
  bool is_open() const { return open_; }
  /// True while any session of this process is open.
  static bool AnyOpen();

  /// Advances one SUMO step. Throws core::RuntimeError when closed or when SUMO fails (a fatal error also
  /// closes the session).
  void Step();
  /// Advances until the simulation time reaches `time_s` (no-op when already there). Throws like Step().
  void StepTo(double time_s);
  /// The simulation time after the last step, in seconds (0 after Start).
  double time_s() const { return time_s_; }
  /// SUMO's step length, in seconds.
  double step_length_s() const { return step_length_s_; }
  /// Wall time spent inside SUMO's own simulation steps since Start, in seconds (for the bridge benchmark;
  /// never in reproducible outputs).
  double step_wall_s() const { return step_wall_s_; }

  /// Ends the simulation; idempotent. Releases the process-wide guard.
  void Close();

  /// Edge ids, sorted; internal edges (ids starting with ':') only when asked for.
  std::vector<std::string> EdgeIds(bool include_internal = false) const;
  /// The connections between normal edges (lane links, internal lanes skipped over), sorted, no duplicates.
  std::vector<SumoConnection> Connections() const;
  /// Vehicles (carts) currently in the network.
  int VehicleCount() const;
  /// The length of an edge's first lane, in metres; refused for an unknown edge.
  SumoResult<double> EdgeLength(const std::string& edge_id) const;
  /// Parking-area ids, sorted.
  std::vector<std::string> ParkingAreaIds() const;
  /// A parking area's capacity in carts (its roadsideCapacity); refused for an unknown id.
  SumoResult<int> ParkingAreaCapacity(const std::string& parking_area_id) const;

 private:
  SumoSession() = default;
  void RequireOpen(const char* what) const;
  void Advance(double target_s);  ///< libsumo's step(target): 0 = one step

  bool open_ = false;
  double time_s_ = 0.0;
  double step_length_s_ = 0.0;
  double step_wall_s_ = 0.0;
};

}  // namespace bagflow::sumo_bridge
