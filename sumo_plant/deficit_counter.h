#pragma once
/// \file
/// A flow realised as whole carts (docs/sumo-plant.md, "Actuation"): the counter gains the flow's carts of
/// each step and gives the whole part; the fraction is carried to the next step, so the carts realised follow
/// the flow without drift. The stations' dispatches and gates and the link plant's permits count this way.

#include <algorithm>
#include <cmath>

#include "sumo_plant/tolerance.h"

namespace bagflow::sumo_plant {

class DeficitCounter {
 public:
  /// Adds `carts` (≥ 0: a flow × Δt) and takes the whole carts due, ⌊credit + kEps⌋; the rest is carried.
  int Take(double carts) {
    credit_ += carts;
    const int whole = static_cast<int>(std::floor(credit_ + kEps));
    if (whole > 0) credit_ = std::max(0.0, credit_ - whole);
    return whole;
  }
  /// Forgets the carried fraction (a flow that is not counted this step).
  void Reset() { credit_ = 0.0; }
  double credit() const { return credit_; }  ///< the carried fraction, carts

 private:
  double credit_ = 0.0;
};

}  // namespace bagflow::sumo_plant
