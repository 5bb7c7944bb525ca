#pragma once
// A node-view square ring A→B→C→D→A of 20 m tracks at 10 m/s and Δt = 1 s (2 steps each); L at A with 3
// carts, U and the EBS at C; every station time 1 s (1 step); U's window [20, 60) s; 2 bags wait at L for U
// at t = 0, so a cart sent straight to U reaches it long before the window opens; U refuses early carts.
// Shared by the early-unloading tests of the flow plant, the LP-MPC and the SUMO plant.

namespace bagflow::test {

inline constexpr const char* kRefuseRing = R"(
name: refuse-ring
view: node
early_unloading: refuse
time: {dt_s: 1, duration_s: 80}
carts: {fleet: 3, initial: {L: 3}, length_m: 1.5, gap_m: 0.5, max_speed_mps: 10}
junctions:
  - {id: A, x_m: 0, y_m: 0}
  - {id: B, x_m: 20, y_m: 0}
  - {id: C, x_m: 20, y_m: 20}
  - {id: D, x_m: 0, y_m: 20}
tracks:
  - {id: AB, from: A, to: B, length_m: 20}
  - {id: BC, from: B, to: C, length_m: 20}
  - {id: CD, from: C, to: D, length_m: 20}
  - {id: DA, from: D, to: A, length_m: 20}
stations:
  - {id: L, kind: loading, junction: A, capacity_carts: 10, load_time_s: 1, store_empty_time_s: 1}
  - {id: U, kind: unloading, junction: C, capacity_carts: 10, unload_time_s: 1, release_time_s: 1,
     window_s: [20, 60]}
  - {id: EBS, kind: storage, junction: C, capacity_carts: 10, store_time_s: 1, release_time_s: 1}
demand:
  initial_bags: [{from: L, to: U, bags: 2}]
)";
;

/// The EBS's line of kRefuseRing, for the variants without it.
inline constexpr const char* kRefuseRingEbs =
    "  - {id: EBS, kind: storage, junction: C, capacity_carts: 10, store_time_s: 1, release_time_s: 1}\n";

}  // namespace bagflow::test
