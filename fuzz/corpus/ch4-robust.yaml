# ch4-robust: the link-density network of thesis ch. 4, after Fig. 4.61 and section 4.6 (docs/design.md,
# "ch4-robust"). Link view: origin links 1 (LS1) and 11 (LS2); source links 27 (-> LS1) and 28 (-> LS2);
# destination links 18 (US1) and 23 (US2); EBS link 15; CDS link 26; all others are network links. Only the
# listed successors exist.
# Every link 64 m at 8 m/s and dt = 1 s: 8 steps a link. Junction ids J1..J22 are derived from the successor
# relation (the end of a link is the start of each successor); 27's empties join origin link 1 at its downstream
# node (J2), 28's at J14. In SUMO the origin links are bag conveyors, not edges: an empty cart on 27 takes a bag
# at the loading point and continues onto 2 (28 onto 12).
# servers (SUMO plant only; the flow models have no servers): every station, the CDS included, lets 2 carts
# leave its parking area at a time (with 1 the CDS could not feed both loading stations on SUMO).
# capacity_carts: 48 on every link is the thesis' x_max; the EBS (150) and CDS (300) hold their carts in
# storage (SUMO parking areas), given as the stations' capacities.
name: ch4-robust
description: "Thesis ch. 4 (Fig. 4.61, section 4.6): link-density model, 28 links, 200 carts, 354 bags"
view: link

time:
  dt_s: 1
  duration_s: 1200

carts:
  fleet: 200
  initial: {CDS: 200}
  length_m: 1.2
  gap_m: 0.1                # SUMO holds floor(64 / 1.3) = 49 per link
  max_speed_mps: 8

sumo:
  step_s: 0.1
  tau_s: 0.1

junctions:
  - {id: J1, x_m: 0, y_m: 0}
  - {id: J2, x_m: 60, y_m: 0}
  - {id: J3, x_m: 120, y_m: 0}
  - {id: J4, x_m: 180, y_m: 0}
  - {id: J5, x_m: 240, y_m: 0}
  - {id: J6, x_m: 300, y_m: 0}
  - {id: J7, x_m: 360, y_m: 0}
  - {id: J8, x_m: 180, y_m: 60}
  - {id: J9, x_m: 300, y_m: 60}
  - {id: J10, x_m: 240, y_m: 60}
  - {id: J11, x_m: 300, y_m: 120}
  - {id: J12, x_m: 120, y_m: 60}
  - {id: J13, x_m: 0, y_m: 60}
  - {id: J14, x_m: 60, y_m: 60}
  - {id: J15, x_m: 180, y_m: 120}
  - {id: J16, x_m: 240, y_m: 120}
  - {id: J17, x_m: 300, y_m: 180}
  - {id: J18, x_m: 360, y_m: 60}
  - {id: J19, x_m: 420, y_m: 0}
  - {id: J20, x_m: 300, y_m: 240}
  - {id: J21, x_m: 300, y_m: 300}
  - {id: J22, x_m: 480, y_m: 0}
tracks:
  - {id: "1", from: J1, to: J2, length_m: 64, capacity_carts: 48, successors: ["2"]}
  - {id: "2", from: J2, to: J3, length_m: 64, capacity_carts: 48, successors: ["3", "7"]}
  - {id: "3", from: J3, to: J4, length_m: 64, capacity_carts: 48, successors: ["4"]}
  - {id: "4", from: J4, to: J5, length_m: 64, capacity_carts: 48, successors: ["5", "8"]}
  - {id: "5", from: J5, to: J6, length_m: 64, capacity_carts: 48, successors: ["6"]}
  - {id: "6", from: J6, to: J7, length_m: 64, capacity_carts: 48, successors: ["18"]}
  - {id: "7", from: J3, to: J8, length_m: 64, capacity_carts: 48, successors: ["15"]}
  - {id: "8", from: J5, to: J9, length_m: 64, capacity_carts: 48, successors: ["24"]}
  - {id: "9", from: J10, to: J11, length_m: 64, capacity_carts: 48, successors: ["25"]}
  - {id: "10", from: J12, to: J8, length_m: 64, capacity_carts: 48, successors: ["15"]}
  - {id: "11", from: J13, to: J14, length_m: 64, capacity_carts: 48, successors: ["12"]}
  - {id: "12", from: J14, to: J12, length_m: 64, capacity_carts: 48, successors: ["13", "10"]}
  - {id: "13", from: J12, to: J15, length_m: 64, capacity_carts: 48, successors: ["14"]}
  - {id: "14", from: J15, to: J10, length_m: 64, capacity_carts: 48, successors: ["16", "9"]}
  - {id: "15", from: J8, to: J16, length_m: 64, capacity_carts: 48, successors: ["19", "20"]}
  - {id: "16", from: J10, to: J17, length_m: 64, capacity_carts: 48, successors: ["17"]}
  - {id: "17", from: J17, to: J18, length_m: 64, capacity_carts: 48, successors: ["23"]}
  - {id: "18", from: J7, to: J19, length_m: 64, capacity_carts: 48, successors: ["26"]}
  - {id: "19", from: J16, to: J20, length_m: 64, capacity_carts: 48, successors: ["21"]}
  - {id: "20", from: J16, to: J21, length_m: 64, capacity_carts: 48, successors: ["22"]}
  - {id: "21", from: J20, to: J6, length_m: 64, capacity_carts: 48, successors: ["6"]}
  - {id: "22", from: J21, to: J17, length_m: 64, capacity_carts: 48, successors: ["17"]}
  - {id: "23", from: J18, to: J19, length_m: 64, capacity_carts: 48, successors: ["26"]}
  - {id: "24", from: J9, to: J10, length_m: 64, capacity_carts: 48, successors: ["16"]}
  - {id: "25", from: J11, to: J5, length_m: 64, capacity_carts: 48, successors: ["5"]}
  - {id: "26", from: J19, to: J22, length_m: 64, capacity_carts: 48, successors: ["27", "28"]}
  - {id: "27", from: J22, to: J2, length_m: 64, capacity_carts: 48, successors: []}
  - {id: "28", from: J22, to: J14, length_m: 64, capacity_carts: 48, successors: []}

stations:
  - {id: LS1, kind: loading, origin_link: "1", source_link: "27", capacity_carts: 48, load_time_s: 1, servers: 2}
  - {id: LS2, kind: loading, origin_link: "11", source_link: "28", capacity_carts: 48, load_time_s: 1, servers: 2}
  - {id: US1, kind: unloading, link: "18", capacity_carts: 48, unload_time_s: 1, servers: 2, window_s: [300, 900]}
  - {id: US2, kind: unloading, link: "23", capacity_carts: 48, unload_time_s: 1, servers: 2, window_s: [450, 1050]}
  - {id: EBS, kind: storage, link: "15", capacity_carts: 150}
  - {id: CDS, kind: depot, link: "26", capacity_carts: 300, servers: 2}

demand:                     # 354 bags
  rates:
    - {from: LS1, to: US1, bags_per_min: 10, start_s: 0, end_s: 600}
    - {from: LS1, to: US2, bags_per_min: 8, start_s: 60, end_s: 660}
    - {from: LS2, to: US1, bags_per_min: 6, start_s: 0, end_s: 540}
    - {from: LS2, to: US2, bags_per_min: 12, start_s: 120, end_s: 720}
  disturbance:              # scenarios I-VII of Table 4.61; disturbance seed = scenario number
    bound:
      - {from: LS1, to: US1, bags_per_min: 4.5}
      - {from: LS1, to: US2, bags_per_min: 2.5}
      - {from: LS2, to: US1, bags_per_min: 3.5}
      - {from: LS2, to: US2, bags_per_min: 4}
    normalised_demand: {I: 1.13, II: 1.14, III: 1.16, IV: 1.19, V: 1.22, VI: 1.25, VII: 1.27}

controller:
  name: mpc
  horizon_steps: 25         # N_h, the prediction horizon
  u_max_carts_per_min: 100  # total outflow per link (4.43)

plant:
  kind: sumo
