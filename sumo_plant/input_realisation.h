#pragma once
/// \file
/// How a SUMO plant realises one input of its model's plan (docs/sumo-plant.md, "Actuation"): at a station,
/// gated by a deficit counter (dispatches, loading, release, unloading); at a diverge, as the input's share
/// of the carts that choose there, by smooth weighted round robin (SumoPlantBase::RoundRobin).

#include "sumo_plant/deficit_counter.h"

namespace bagflow::sumo_plant {

struct InputRealisation {
  bool gated = false;  ///< realised at a station (else a share at a diverge)
  /// SUMO has the connection the input needs (the network graph may allow more, e.g. a U-turn).
  bool connected = false;
  DeficitCounter due;         ///< gated: the carts due
  double share_credit = 0.0;  ///< a share: its round-robin credit
};

}  // namespace bagflow::sumo_plant
