#pragma once
// The smallest node-view scenario, shared by the scenario, calibration and identification tests: a two-track
// loop A⇄B (16 m each at 10 m/s), L at A and U at B, each holding 5 carts with 0.5 s station times.

namespace bagflow::test {

inline constexpr const char* kTinyNode = R"(
name: tiny
view: node
time: {dt_s: 0.5, duration_s: 10}
carts: {fleet: 3, initial: {L: 2, U: 1}, length_m: 1.5, gap_m: 0.1, max_speed_mps: 10}
junctions:
  - {id: A, x_m: 0, y_m: 0}
  - {id: B, x_m: 16, y_m: 0}
tracks:
  - {id: AB, from: A, to: B, length_m: 16}
  - {id: BA, from: B, to: A, length_m: 16}
stations:
  - {id: L, kind: loading, junction: A, capacity_carts: 5, load_time_s: 0.5, store_empty_time_s: 0.5}
  - {id: U, kind: unloading, junction: B, capacity_carts: 5, unload_time_s: 0.5, release_time_s: 0.5,
     window_s: [2, 8]}
demand:
  rates:
    - {from: L, to: U, bags_per_s: 1, start_s: 0, end_s: 4}
)";
;

}  // namespace bagflow::test
