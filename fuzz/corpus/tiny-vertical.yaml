name: tiny-vertical
view: vertical
time: {dt_s: 1, duration_s: 20}
carts: {fleet: 10, initial: {L: 10}, max_speed_mps: 1}
junctions: [{id: A}, {id: B}]
tracks:
  - {id: AB, from: A, to: B, length_m: 3}
  - {id: BA, from: B, to: A, length_m: 3}
stations:
  - {id: L, kind: loading, junction: A}
  - {id: U, kind: unloading, junction: B}
demand:
  rates:
    - {from: L, to: U, bags_per_s: 0.5, start_s: 0, end_s: 10}
