# terminal: a single-terminal DCV baggage system that SUMO can play physically (docs/design.md, "terminal").
# Node view. A one-way loop, clockwise in the drawing: the make-up row A0..A9 (y = 160 m) runs east, the right
# side A9-R-B9 south, the check-in row B9..B0 (y = 0) west, the left side B0-L-A0 north; an up chord B4->A4
# lets loaded carts from C1-C3 skip the left side, a down chord A7->B7 lets empties from M1-M5 skip the right
# side (route choices for both kinds of cart). Check-in (loading) C1@B8, C2@B6, C3@B5, C4@B3, C5@B2;
# make-up (unloading) M1@A1, M2@A2, M3@A3, M4@A5, M5@A6, M6@A8; EBS at L (on the way of every loaded cart that
# takes the left side); depot DEP at R (on the way of every empty that takes the right side).
# Why each number:
# - Tracks 40 m (rows), 80 m (sides), 160 m (chords) at 8 m/s: with dt = 5 s every track is a whole number of
#   steps (1, 2, 4), so the models round no travel time; the loop is 1 040 m, the longest trip 17 steps.
# - Carts 1.2 m with a 0.1 m gap (ch4-robust's): a 40 m track holds 30 carts; SUMO's Krauss bound
#   v / (length + gap + v tau) = 8 / 2.1 = 3.8 carts/s is u_max, the most a lane discharges.
# - Check-in: load 5 s on 1 server, 0.2 carts/s a station (SUMO measures 0.198, terminal.calibration.yaml),
#   1.0 carts/s for the five. The schedule's busiest 5 minutes bring 0.77 bags/s: 78 % of what check-in can
#   load, so static is good but not trivially perfect. Make-up: unload 4 s on 2 servers, 0.5 carts/s, well
#   above a flight's peak of 0.2 bags/s. EBS and depot: 2 servers, 1-2 s.
# - Stacks: 30 empties at check-in (20 at t = 0), 40 at make-up, EBS 100 (static peaks at 37), depot 200
#   (100 at t = 0). SUMO holds them in off-lane parking areas, so a stack need not fit its 10 m spur
#   (docs/sumo-export.md, "Stations: parking areas").
# - Fleet 200: the peak keeps about 0.8 carts/s x a ~170 s round trip = 140 carts moving, plus the stacks;
#   static delivers the same with 160 or 260 carts, and more carts only circulate.
# - Flights (demand.flights, docs/scenario-format.md): six narrow-bodies of 130-180 bags, 930 in all,
#   departing every 150 s from 2 400 s. Make-up opens 30 min and closes 5 min before departure; check-in runs
#   from 40 to 10 min before with its peak 25 min before, so 5.6 % of a flight's bags arrive before its
#   make-up opens and belong in the EBS. A real make-up opens 2-3 h before departure: the schedule is
#   compressed so that a 50-minute run holds every window whole (the last closes at 2 850 s; the run ends
#   150 s later).
# - dt = 5 s and N_p = 16 (80 s): the ILP-MPC plans a typical loaded trip ahead (8-17 steps, `bagflow
#   validate`), which at N_p = 12 it did not (empties stayed at make-up while check-in ran dry, gridlock on
#   the flow plant); its median step is 0.2-0.4 s on the flow plant and 0.18 s on SUMO (2 shared cores), a
#   few steps at the 10 s time limit falling back.
# - early_unloading: refuse: a make-up lateral opens at its window, so an early cart is stored in the EBS,
#   waits or circulates (docs/design.md, "Early unloading").
# - kpi: the warm-up ends when the first make-up opens (600 s): before it the loop only fills. Throughput per
#   quarter of an hour.
name: terminal
description: "A single terminal: 5 check-in, 6 make-up stations, EBS, depot, 200 carts, 6 flights, 930 bags"
view: node
early_unloading: refuse

kpi:
  warmup_s: 600
  period_s: 900

time:
  dt_s: 5
  duration_s: 3000

carts:
  fleet: 200
  initial: {C1: 20, C2: 20, C3: 20, C4: 20, C5: 20, DEP: 100}
  length_m: 1.2
  gap_m: 0.1
  max_speed_mps: 8
  accel_mps2: 2.5
  decel_mps2: 4.5
  emergency_decel_mps2: 9

sumo:
  step_s: 0.1
  tau_s: 0.1

junctions:
  - {id: A0, x_m: 0, y_m: 160}
  - {id: A1, x_m: 40, y_m: 160}
  - {id: A2, x_m: 80, y_m: 160}
  - {id: A3, x_m: 120, y_m: 160}
  - {id: A4, x_m: 160, y_m: 160}
  - {id: A5, x_m: 200, y_m: 160}
  - {id: A6, x_m: 240, y_m: 160}
  - {id: A7, x_m: 280, y_m: 160}
  - {id: A8, x_m: 320, y_m: 160}
  - {id: A9, x_m: 360, y_m: 160}
  - {id: R, x_m: 360, y_m: 80}
  - {id: B9, x_m: 360, y_m: 0}
  - {id: B8, x_m: 320, y_m: 0}
  - {id: B7, x_m: 280, y_m: 0}
  - {id: B6, x_m: 240, y_m: 0}
  - {id: B5, x_m: 200, y_m: 0}
  - {id: B4, x_m: 160, y_m: 0}
  - {id: B3, x_m: 120, y_m: 0}
  - {id: B2, x_m: 80, y_m: 0}
  - {id: B1, x_m: 40, y_m: 0}
  - {id: B0, x_m: 0, y_m: 0}
  - {id: L, x_m: 0, y_m: 80}

tracks:
  - {id: A0-A1, from: A0, to: A1, length_m: 40}
  - {id: A1-A2, from: A1, to: A2, length_m: 40}
  - {id: A2-A3, from: A2, to: A3, length_m: 40}
  - {id: A3-A4, from: A3, to: A4, length_m: 40}
  - {id: A4-A5, from: A4, to: A5, length_m: 40}
  - {id: A5-A6, from: A5, to: A6, length_m: 40}
  - {id: A6-A7, from: A6, to: A7, length_m: 40}
  - {id: A7-A8, from: A7, to: A8, length_m: 40}
  - {id: A8-A9, from: A8, to: A9, length_m: 40}
  - {id: A9-R, from: A9, to: R, length_m: 80}
  - {id: R-B9, from: R, to: B9, length_m: 80}
  - {id: B9-B8, from: B9, to: B8, length_m: 40}
  - {id: B8-B7, from: B8, to: B7, length_m: 40}
  - {id: B7-B6, from: B7, to: B6, length_m: 40}
  - {id: B6-B5, from: B6, to: B5, length_m: 40}
  - {id: B5-B4, from: B5, to: B4, length_m: 40}
  - {id: B4-B3, from: B4, to: B3, length_m: 40}
  - {id: B3-B2, from: B3, to: B2, length_m: 40}
  - {id: B2-B1, from: B2, to: B1, length_m: 40}
  - {id: B1-B0, from: B1, to: B0, length_m: 40}
  - {id: B0-L, from: B0, to: L, length_m: 80}
  - {id: L-A0, from: L, to: A0, length_m: 80}
  - {id: B4-A4, from: B4, to: A4, length_m: 160}
  - {id: A7-B7, from: A7, to: B7, length_m: 160}

stations:
  - {id: C1, kind: loading, junction: B8, capacity_carts: 30, load_time_s: 5, store_empty_time_s: 1, servers: 1}
  - {id: C2, kind: loading, junction: B6, capacity_carts: 30, load_time_s: 5, store_empty_time_s: 1, servers: 1}
  - {id: C3, kind: loading, junction: B5, capacity_carts: 30, load_time_s: 5, store_empty_time_s: 1, servers: 1}
  - {id: C4, kind: loading, junction: B3, capacity_carts: 30, load_time_s: 5, store_empty_time_s: 1, servers: 1}
  - {id: C5, kind: loading, junction: B2, capacity_carts: 30, load_time_s: 5, store_empty_time_s: 1, servers: 1}
  - {id: M1, kind: unloading, junction: A1, capacity_carts: 40, unload_time_s: 4, release_time_s: 1, servers: 2}
  - {id: M2, kind: unloading, junction: A2, capacity_carts: 40, unload_time_s: 4, release_time_s: 1, servers: 2}
  - {id: M3, kind: unloading, junction: A3, capacity_carts: 40, unload_time_s: 4, release_time_s: 1, servers: 2}
  - {id: M4, kind: unloading, junction: A5, capacity_carts: 40, unload_time_s: 4, release_time_s: 1, servers: 2}
  - {id: M5, kind: unloading, junction: A6, capacity_carts: 40, unload_time_s: 4, release_time_s: 1, servers: 2}
  - {id: M6, kind: unloading, junction: A8, capacity_carts: 40, unload_time_s: 4, release_time_s: 1, servers: 2}
  - {id: EBS, kind: storage, junction: L, capacity_carts: 100, store_time_s: 2, release_time_s: 2, servers: 2}
  - {id: DEP, kind: depot, junction: R, capacity_carts: 200, store_time_s: 1, release_time_s: 1, servers: 2}

demand:
  flights:
    makeup: {open_before_s: 1800, close_before_s: 300}
    checkin: {open_before_s: 2400, peak_before_s: 1500, close_before_s: 600,
              shares: {C1: 1, C2: 1, C3: 1, C4: 1, C5: 1}}
    list:
      - {id: F1, station: M1, departure_s: 2400, bags: 150}
      - {id: F2, station: M4, departure_s: 2550, bags: 170}
      - {id: F3, station: M2, departure_s: 2700, bags: 140}
      - {id: F4, station: M5, departure_s: 2850, bags: 180}
      - {id: F5, station: M3, departure_s: 3000, bags: 130}
      - {id: F6, station: M6, departure_s: 3150, bags: 160}

controller:
  name: ilp
  horizon_steps: 16
  ilp_iterations: 3
  u_max_carts_per_s: 3.8

plant:
  kind: sumo

calibration: terminal.calibration.yaml
