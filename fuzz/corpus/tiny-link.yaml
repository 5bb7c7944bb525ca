name: tiny-link
view: link
time: {dt_s: 1, duration_s: 100}
carts: {fleet: 10, initial: {LS: 10}, max_speed_mps: 1}
junctions: [{id: A}, {id: B}, {id: C}, {id: D}, {id: E}]
tracks:
  - {id: o, from: A, to: B, length_m: 2, capacity_carts: 20, successors: [n]}
  - {id: n, from: B, to: C, length_m: 3, capacity_carts: 5, successors: [d]}
  - {id: d, from: C, to: D, length_m: 2, capacity_carts: 20, successors: [c]}
  - {id: c, from: D, to: E, length_m: 2, capacity_carts: 20, successors: [s]}
  - {id: s, from: E, to: B, length_m: 2, capacity_carts: 20, successors: []}
stations:
  - {id: LS, kind: loading, origin_link: o, source_link: s, capacity_carts: 20}
  - {id: US, kind: unloading, link: d, capacity_carts: 20, window_s: [0, 100]}
  - {id: CDS, kind: depot, link: c, capacity_carts: 50}
demand:
  initial_bags: [{from: LS, to: US, bags: 10}]
controller: {u_max_carts_per_s: 4}
