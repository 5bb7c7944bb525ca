#pragma once
// A node-view triangle A→B→C→A of 30 m tracks at 10 m/s and Δt = 1 s (3 steps each); L at A with 6 carts,
// U at C; carts take 2 m; 5 bags wait at L for U; u_max 100 carts/s. Shared by the node model's tests.

namespace bagflow::test {

inline constexpr const char* kTriangle = R"(
view: node
time: {dt_s: 1, duration_s: 100}
carts: {fleet: 6, initial: {L: 6}, length_m: 1.5, gap_m: 0.5, max_speed_mps: 10}
junctions: [{id: A}, {id: B}, {id: C}]
tracks:
  - {id: AB, from: A, to: B, length_m: 30}
  - {id: BC, from: B, to: C, length_m: 30}
  - {id: CA, from: C, to: A, length_m: 30}
stations:
  - {id: L, kind: loading, junction: A, capacity_carts: 10, load_time_s: 1, store_empty_time_s: 2}
  - {id: U, kind: unloading, junction: C, capacity_carts: 10,
     unload_time_s: 3, release_time_s: 1, window_s: [5, 50]}
demand:
  initial_bags: [{from: L, to: U, bags: 5}]
controller: {u_max_carts_per_s: 100}
)";
;

}  // namespace bagflow::test
