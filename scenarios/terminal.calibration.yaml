# A bagflow calibration (docs/calibration.md), written by bagflow calibrate.
format: bagflow-calibration-1
scenario: "terminal"
layout_sha256: 065ea509c2c5c14d479e316aad83bdba54fa3c9b1e8157e6244dc44a935c9e58
seed: 1
stations:
  - {id: "C1", in_rate_carts_per_s: 0.753012, out_rate_carts_per_s: 0.198347}
  - {id: "C2", in_rate_carts_per_s: 0.753012, out_rate_carts_per_s: 0.198347}
  - {id: "C3", in_rate_carts_per_s: 0.753012, out_rate_carts_per_s: 0.198347}
  - {id: "C4", in_rate_carts_per_s: 0.753012, out_rate_carts_per_s: 0.198347}
  - {id: "C5", in_rate_carts_per_s: 0.753012, out_rate_carts_per_s: 0.198347}
  - {id: "M1", in_rate_carts_per_s: 0.506108, out_rate_carts_per_s: 1.44099}
  - {id: "M2", in_rate_carts_per_s: 0.506108, out_rate_carts_per_s: 1.44099}
  - {id: "M3", in_rate_carts_per_s: 0.506108, out_rate_carts_per_s: 1.44099}
  - {id: "M4", in_rate_carts_per_s: 0.506108, out_rate_carts_per_s: 1.44099}
  - {id: "M5", in_rate_carts_per_s: 0.506108, out_rate_carts_per_s: 1.44099}
  - {id: "M6", in_rate_carts_per_s: 0.506108, out_rate_carts_per_s: 1.44099}
  - {id: "EBS", in_rate_carts_per_s: 0.79235, out_rate_carts_per_s: 0.987654}
  - {id: "DEP", in_rate_carts_per_s: 0.781671, out_rate_carts_per_s: 0.964456}
tracks:
  - {id: "A0-A1", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "A1-A2", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "A2-A3", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "A3-A4", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "A4-A5", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "A5-A6", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "A6-A7", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "A7-A8", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "A8-A9", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "A9-R", saturation_flow_carts_per_s: 3.76797, capacity_carts: 62, jam_spacing_m: 1.301}
  - {id: "R-B9", saturation_flow_carts_per_s: 3.76797, capacity_carts: 62, jam_spacing_m: 1.301}
  - {id: "B9-B8", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "B8-B7", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "B7-B6", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "B6-B5", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "B5-B4", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "B4-B3", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "B3-B2", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "B2-B1", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "B1-B0", saturation_flow_carts_per_s: 3.76797, capacity_carts: 31, jam_spacing_m: 1.301}
  - {id: "B0-L", saturation_flow_carts_per_s: 3.76797, capacity_carts: 62, jam_spacing_m: 1.301}
  - {id: "L-A0", saturation_flow_carts_per_s: 3.76797, capacity_carts: 62, jam_spacing_m: 1.301}
  - {id: "B4-A4", saturation_flow_carts_per_s: 3.76797, capacity_carts: 123, jam_spacing_m: 1.301}
  - {id: "A7-B7", saturation_flow_carts_per_s: 3.76797, capacity_carts: 123, jam_spacing_m: 1.301}
merges:
  - junction: "A1"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "A0-A1", capacity_carts_per_s: 0}
      - {link: "M1.out", capacity_carts_per_s: 3.81667}
  - junction: "A2"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "A1-A2", capacity_carts_per_s: 0}
      - {link: "M2.out", capacity_carts_per_s: 3.81667}
  - junction: "A3"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "A2-A3", capacity_carts_per_s: 0}
      - {link: "M3.out", capacity_carts_per_s: 3.81667}
  - junction: "A4"
    capacity_carts_per_s: 3.8
    inputs:
      - {link: "A3-A4", capacity_carts_per_s: 0}
      - {link: "B4-A4", capacity_carts_per_s: 3.8}
  - junction: "A5"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "A4-A5", capacity_carts_per_s: 0}
      - {link: "M4.out", capacity_carts_per_s: 3.81667}
  - junction: "A6"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "A5-A6", capacity_carts_per_s: 0}
      - {link: "M5.out", capacity_carts_per_s: 3.81667}
  - junction: "A8"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "A7-A8", capacity_carts_per_s: 0}
      - {link: "M6.out", capacity_carts_per_s: 3.81667}
  - junction: "R"
    capacity_carts_per_s: 3.8
    inputs:
      - {link: "A9-R", capacity_carts_per_s: 0}
      - {link: "DEP.out", capacity_carts_per_s: 3.8}
  - junction: "B8"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "B9-B8", capacity_carts_per_s: 0}
      - {link: "C1.out", capacity_carts_per_s: 3.81667}
  - junction: "B7"
    capacity_carts_per_s: 3.8
    inputs:
      - {link: "B8-B7", capacity_carts_per_s: 0}
      - {link: "A7-B7", capacity_carts_per_s: 3.8}
  - junction: "B6"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "B7-B6", capacity_carts_per_s: 0}
      - {link: "C2.out", capacity_carts_per_s: 3.81667}
  - junction: "B5"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "B6-B5", capacity_carts_per_s: 0}
      - {link: "C3.out", capacity_carts_per_s: 3.81667}
  - junction: "B3"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "B4-B3", capacity_carts_per_s: 0}
      - {link: "C4.out", capacity_carts_per_s: 3.81667}
  - junction: "B2"
    capacity_carts_per_s: 3.81667
    inputs:
      - {link: "B3-B2", capacity_carts_per_s: 0}
      - {link: "C5.out", capacity_carts_per_s: 3.81667}
  - junction: "L"
    capacity_carts_per_s: 3.8
    inputs:
      - {link: "B0-L", capacity_carts_per_s: 0}
      - {link: "EBS.out", capacity_carts_per_s: 3.8}
