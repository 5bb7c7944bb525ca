# Travel-time models fitted to SUMO traversals (docs/travel-time.md, docs/outputs.md).
scenario: ch4-robust-jam
experiment: jam
jam_density_per_m: 0.7692307692
u_max_carts_per_s: 1.666666667
all:
  traversals: 7784
  discharge_carts_per_s: 0.06375123723
  greenshields_jam_density_per_m: 9.628212077
  triangular_wave_speed_mps: 0.6799706322
  bpr_alpha: 64.35256229
  bpr_beta: 20
split: "tracks alternately in halves 0 and 1 within each track class"
half_0:
  traversals: 4274
  discharge_carts_per_s: 0.08671435507
  greenshields_jam_density_per_m: 30.17069892
  triangular_wave_speed_mps: 0.6859201829
  bpr_alpha: 0.02389980309
  bpr_beta: 0.5
half_1:
  traversals: 3510
  discharge_carts_per_s: 0.05405187282
  greenshields_jam_density_per_m: 6.259491609
  triangular_wave_speed_mps: 0.6779728536
  bpr_alpha: 76.14625081
  bpr_beta: 20
