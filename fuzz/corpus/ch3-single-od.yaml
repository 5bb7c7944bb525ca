# ch3-single-od: the single origin-destination network of thesis ch. 3, after Fig. 3.4 and Table 3.1
# (docs/design.md, "ch3-single-od"). Vertical-queue view: origin 1, destination 5, junctions 2, 3, 4; every
# track 40 m, so at v = dt = sqrt(2) a track is 20 steps after snapping (shortest route 2 tracks, alternatives 3).
# Carts appear at the origin and leave at the destination (assumption A2): no fleet, no return. Flow plant only.
name: ch3-single-od
description: "Thesis ch. 3 (Fig. 3.4, Table 3.1): one origin, one destination, 6 tracks of 20 steps"
view: vertical

time:
  dt_s: 1.41421356
  sim_steps: 100            # N_sim

carts:
  max_speed_mps: 1.41421356

junctions:
  - {id: "1", x_m: 0, y_m: 20}
  - {id: "2", x_m: 30, y_m: 40}
  - {id: "3", x_m: 30, y_m: 0}
  - {id: "4", x_m: 60, y_m: 20}
  - {id: "5", x_m: 90, y_m: 40}

tracks:
  - {id: "1-2", from: "1", to: "2", length_m: 40}
  - {id: "1-3", from: "1", to: "3", length_m: 40}
  - {id: "2-4", from: "2", to: "4", length_m: 40}
  - {id: "2-5", from: "2", to: "5", length_m: 40}
  - {id: "3-4", from: "3", to: "4", length_m: 40}
  - {id: "4-5", from: "4", to: "5", length_m: 40}

stations:
  - {id: "1", kind: loading, junction: "1"}
  - {id: "5", kind: unloading, junction: "5", window_s: [56.5685, 98.9949]}   # steps 40-70

demand:
  initial_bags:
    - {from: "1", to: "5", bags: 10}
  rates:                    # base demand 1.5 bags/s on steps [0, 30) = [0, 30 dt) s
    - {from: "1", to: "5", bags_per_s: 1.5, start_s: 0, end_s: 42.4264068}
  disturbance:              # the perturbation 'perturbed': U(0, 1) per step on steps [0, 30), sum of squares 4.02
    perturbation: {energy: 4.02, first_step: 0, end_step: 30, seed: 1}

controller:
  name: vlp
  horizon_steps: 12         # N_p
  u_max_carts_per_s: 4
  weights: {alpha1: 1, alpha2: 125, alpha3: 1, c1_flow: 100, c2_flow: 0.2, c_tw: 1, c_gamma: 40}

plant:
  kind: flow
