#pragma once
/// \file
/// Station handling on servers (docs/sumo-plant.md, "Station logic"): loading, release, unloading and storing
/// take the station's out- or in-time on one of its `servers` servers (at least one), first come first
/// served, per station and direction.

#include <vector>

#include "network/scenario.h"

namespace bagflow::sumo_plant {

class HandlingServers {
 public:
  /// `scenario` must outlive the servers.
  explicit HandlingServers(const network::Scenario& scenario);

  /// The first free server of `station` for a cart arriving at `now_s` (out: loading or release; else
  /// unloading or storing); returns when its handling ends.
  double Reserve(int station, bool out, double now_s);
  /// The station's servers (at least one).
  int count(int station) const { return static_cast<int>(stations_[station].free_in_s.size()); }

 private:
  struct Station {
    std::vector<double> free_in_s, free_out_s;  ///< per server: when it is free
  };
  const network::Scenario& scenario_;
  std::vector<Station> stations_;
};

}  // namespace bagflow::sumo_plant
