#pragma once
/// \file
/// The SUMO plants' one tolerance: counts of carts, credits and times (model seconds, rounded to 1e-6 s)
/// within kEps of each other are equal, so a deficit counter at 2.9999999999 releases its third cart and a
/// handling ending "now" ends now.

namespace bagflow::sumo_plant {

inline constexpr double kEps = 1e-9;

}  // namespace bagflow::sumo_plant
