# A bagflow calibration (docs/calibration.md), written by bagflow calibrate.
format: bagflow-calibration-1
scenario: "ch4-robust"
layout_sha256: 3af2e1309b1ca94a4d8a39a0f430eb4d441988489689a51db0d307e2c575bc0c
seed: 1
stations:
  - {id: "LS1", in_rate_carts_per_s: 0.781671, out_rate_carts_per_s: 1.31233}
  - {id: "LS2", in_rate_carts_per_s: 0.781671, out_rate_carts_per_s: 1.31233}
  - {id: "US1", in_rate_carts_per_s: 0.781671, out_rate_carts_per_s: 1.49464}
  - {id: "US2", in_rate_carts_per_s: 0.781671, out_rate_carts_per_s: 1.49464}
  - {id: "EBS", in_rate_carts_per_s: 0.788043, out_rate_carts_per_s: 0.359051}
  - {id: "CDS", in_rate_carts_per_s: 0.865672, out_rate_carts_per_s: 0.985384}
tracks:
  - {id: "2", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "3", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "4", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "5", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "6", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "7", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "8", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "9", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "10", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "12", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "13", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "14", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "15", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "16", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "17", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "18", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "19", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "20", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "21", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "22", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "23", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "24", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "25", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "26", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "27", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
  - {id: "28", saturation_flow_carts_per_s: 3.76797, capacity_carts: 50, jam_spacing_m: 1.301}
merges:
  - junction: "J5"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "4", capacity_carts_per_s: 3.81667}
      - {link: "25", capacity_carts_per_s: 0}
  - junction: "J6"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "5", capacity_carts_per_s: 3.81667}
      - {link: "21", capacity_carts_per_s: 0}
  - junction: "J8"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "7", capacity_carts_per_s: 3.81667}
      - {link: "10", capacity_carts_per_s: 0}
  - junction: "J10"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "14", capacity_carts_per_s: 0}
      - {link: "24", capacity_carts_per_s: 3.81667}
  - junction: "J17"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "16", capacity_carts_per_s: 0}
      - {link: "22", capacity_carts_per_s: 3.81667}
  - junction: "J19"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "18", capacity_carts_per_s: 3.81667}
      - {link: "23", capacity_carts_per_s: 0}
