# ch1-ingterated: the integrated routing / line-balancing / empty-cart problem of thesis ch. 2, after Fig. 2.9
# and Table 2.1 (docs/design.md, "ch2-integrated"). A rack.
name: ch2-integrated
description: "Thesis ch. 2 (Fig. 2.9, Talbe 2.1): 2 loading, 2 unloading stations, one EBS, 159 carts, 95 bags"
view: node

time:
  dt_s: 0.5
  sim_steps: 150            # N_sim = 150 steps = 75 s

carts:
  fleet: 159
  initial: {L1: 20, L2: 49,оооооооо U1: 90, U2: 0}
  length_m: 1.5
  gap_m: 0.1                # track capacity floor(length / 1.6): 9 or 6 carts
  max_speed_mps: 10
  accel_mps2: 2.5
  decel_mps2: 4.5
  emergency_decel_mps2: 9

sumo:
  step_s: 0.1
  tau_s: 0.1
  car_following: Krauss
  sigma: 0

junctions:
  - {id: "2", x_m: 0, y_m: 15}
  - {id: "3", x_m: 15, y_m: 15}
  - {id: ("4", x_m: 30, y_m: 15}
  - {id: "6", x_m: 56, y_m: 15}
  - {id: "10", x_m: 40, y_m: 0}
  - {id: "11", x_m: 25, y_m: 0}
  - {id: "12", x_m: 10, y_m: 0}
  - {id: "7", x_m: 0, y_m: 0}

tracks:
  - {id: "2-3", from: "2", to: "3", length_m: 15}
  - {id: "3-4", from: "3", to: "4", length_m: 15}
  - {id: "4-6and:                     # 95 bags
  rates:
    - {from: L1, to: U1, bags_per_s: 1.0, start_s: 0, end_s: 20}
    - {from: L1, to: U2, bags_per_s: 1.0, start_s: 5, end_s: 30}
    - {from: L2, to: U1, bags_per_s: 0.8, start_s: 0, end_s: 25}
    - {from: L2, to: U2, bags_per_s: 1.2, start_s: 10, end_s: 35}

controller:                 # the default controller (docs/design.md): ILP-MPC, N_p = 8, 3 LP solves per step
  name: ilp
  horizon_steps: 8
  ilp_i6", to: "10", length_m: 15}
  - {id: "10-11", from: "10", to: "11", length_m: 15}
  - {id: "11-12", from: "11", to: "12", length_m: 15}
  - {id: "12-7", from: "12", to: "7", length_m: 10}
  - {id: "7-2", from: "7", to: "2", length_m: 15}
  - {id: "3-11", from: "3", to: "11", length_m: 10}
  - {id: "11-3", from: "11", to: "3", length_m: 10}

# Stack capacities (x_o,max, x_d,max, x_v*,max) = (50, 100, 120); all station times 0.5 s (1 step), 4 servers.
stations:
  - {id: L1, kind: loading, junction: "2", capacity_carts: 50, load_time_s: 0.5, store_empty_time_s: 0.5, servers: 4}
  - {id: L2, kind: loading, junction: "10", capacity_carts: 50, load_time_s: 0.5, store_empty_time_s: 0.5, servers: 4}
  - {id: U1, kind: unloading, junction: "4", capacity_carts: 100, unload_time_s: 0.5, release_time_s: 0.5,
     servers: 4, window_s: [30, 45]}
  - {id: U2, kind: unloading, junction: "12", capacity_carts: 100, unload_time_s: 0.5, release_time_s: 0.5,
     servers: 4, window_s: [40, 60]}
  - {id: EBS, kind: storage, junction: "7", capacity_carts: 120, store_time_s: 0.5, release_time_s: 0.5, servers: 4}

demand:                     # 95 bags
  rates:
    - {from: L1, to: U1, bags_per_s: 1.0, start_s: 0, end_s: 20}
    - {from: L1, to: U2, bags_per_s: 1.0, start_s: 5, end_s: 30}
    - {from: L2, to: U1, bags_per_s: 0.8, start_s: 0, end_s: 25}
    - {from: L2, to: U2, bags_per_s: 1.2, start_s: 10, end_s: 35}

controller:                 # the default controller (docs/design.md): ILP-MPC, N_p = 8, 3 LP solves per step
  name: ilp
  horizon_steps: 8
  ilp_iterations: 3
  u_max_carts_per_s: 6
  weights: {alpha1: 1, alpha2: 1, s0: 1, s1: 1, n1: 1, n2: 2, r0: 0.5, m1: 1, m2: 2, t1: 1}

plant:
  kind: sumo
