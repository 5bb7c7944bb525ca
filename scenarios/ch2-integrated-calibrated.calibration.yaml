# A bagflow calibration (docs/calibration.md), written by bagflow calibrate.
format: bagflow-calibration-1
scenario: "ch2-integrated"
layout_sha256: 540ae8f6536e8ef5c21f7b5897d2c400f9238922996def3fcd1bb8f5efedc639
seed: 1
stations:
  - {id: "L1", in_rate_carts_per_s: 0.736041, out_rate_carts_per_s: 1.26582}
  - {id: "L2", in_rate_carts_per_s: 0.736041, out_rate_carts_per_s: 1.26582}
  - {id: "U1", in_rate_carts_per_s: 0.761155, out_rate_carts_per_s: 0.950016}
  - {id: "U2", in_rate_carts_per_s: 0.761155, out_rate_carts_per_s: 0.950016}
  - {id: "EBS", in_rate_carts_per_s: 0.753247, out_rate_carts_per_s: 0.864456}
tracks:
  - {id: "2-3", saturation_flow_carts_per_s: 3.74208, capacity_carts: 10, jam_spacing_m: 1.601}
  - {id: "3-4", saturation_flow_carts_per_s: 3.74208, capacity_carts: 10, jam_spacing_m: 1.601}
  - {id: "4-6", saturation_flow_carts_per_s: 3.74208, capacity_carts: 7, jam_spacing_m: 1.601}
  - {id: "6-10", saturation_flow_carts_per_s: 3.74208, capacity_carts: 10, jam_spacing_m: 1.601}
  - {id: "10-11", saturation_flow_carts_per_s: 3.74208, capacity_carts: 10, jam_spacing_m: 1.601}
  - {id: "11-12", saturation_flow_carts_per_s: 3.74208, capacity_carts: 10, jam_spacing_m: 1.601}
  - {id: "12-7", saturation_flow_carts_per_s: 3.74208, capacity_carts: 7, jam_spacing_m: 1.601}
  - {id: "7-2", saturation_flow_carts_per_s: 3.74208, capacity_carts: 10, jam_spacing_m: 1.601}
  - {id: "3-11", saturation_flow_carts_per_s: 3.74208, capacity_carts: 7, jam_spacing_m: 1.601}
  - {id: "11-3", saturation_flow_carts_per_s: 3.74208, capacity_carts: 7, jam_spacing_m: 1.601}
merges:
  - junction: "2"
    capacity_carts_per_s: 4.05
    inputs:
      - {link: "7-2", capacity_carts_per_s: 0}
      - {link: "L1.out", capacity_carts_per_s: 4.05}
  - junction: "3"
    capacity_carts_per_s: 4.05
    inputs:
      - {link: "2-3", capacity_carts_per_s: 0}
      - {link: "11-3", capacity_carts_per_s: 4.05}
  - junction: "4"
    capacity_carts_per_s: 4.13333
    inputs:
      - {link: "3-4", capacity_carts_per_s: 0}
      - {link: "U1.out", capacity_carts_per_s: 4.13333}
  - junction: "10"
    capacity_carts_per_s: 4.05
    inputs:
      - {link: "6-10", capacity_carts_per_s: 0}
      - {link: "L2.out", capacity_carts_per_s: 4.05}
  - junction: "11"
    capacity_carts_per_s: 4.05
    inputs:
      - {link: "10-11", capacity_carts_per_s: 0}
      - {link: "3-11", capacity_carts_per_s: 4.05}
  - junction: "12"
    capacity_carts_per_s: 4.13333
    inputs:
      - {link: "11-12", capacity_carts_per_s: 0}
      - {link: "U2.out", capacity_carts_per_s: 4.13333}
  - junction: "7"
    capacity_carts_per_s: 4.05
    inputs:
      - {link: "12-7", capacity_carts_per_s: 0}
      - {link: "EBS.out", capacity_carts_per_s: 4.05}
