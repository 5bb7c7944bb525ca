# The Monte-Carlo robust study (docs/sweeps.md, "ch4-monte-carlo"): ch4-robust on SUMO with Poisson bag
# arrivals, 20 seeds x nominal and Table 4.61's disturbances I-VII x the static baseline, MPC, TB-MPC and
# the optimised TB-MPC: 640 runs; aggregate.csv gives each controller's on-time share, loss and normalised
# cost per disturbance with 95 % confidence intervals over the seeds.
#   bagflow sweep sweeps/ch4-monte-carlo.yaml --out runs/ch4-monte-carlo --jobs 2
#   mpirun -n 2 --bind-to none bagflow sweep sweeps/ch4-monte-carlo.yaml --out runs/ch4-monte-carlo --jobs 1
# A part of it, the same runs under the same names (so a later full sweep into the same DIR resumes them):
#   bagflow sweep sweeps/ch4-monte-carlo.yaml --out runs/ch4-mc --only seeds=1:3 --only disturbances=nominal,IV
name: ch4-monte-carlo
combine: product
scenarios: [../scenarios/ch4-robust.yaml]
plants: [sumo]
disturbances: [nominal, I, II, III, IV, V, VI, VII]
controllers: [static, mpc, tb-mpc, tb-mpc-opt]
set:
  demand.poisson: [true]
seeds: 1:20
