# terminal.yaml on SUMO at its own demand and at 1.7x (check-in saturated at the peak): the heuristics and
# ILP-MPC with the thesis' cost and with the operator cost (docs/lp-mpc.md, "Operator cost"). About 50 min
# on two cores (8 runs of 3-12 min):
#   bagflow sweep sweeps/terminal-load.yaml --out results/terminal-load --jobs 2
# Hand-picked points (combine: list): static and SOA do not read controller.cost, so they run once each.
name: terminal-load
combine: list
scenarios: [../scenarios/terminal.yaml]
plants: [sumo]
controllers: [static, soa, ilp, ilp, static, soa, ilp, ilp]
demand_factors: [1, 1, 1, 1, 1.7, 1.7, 1.7, 1.7]
set:
  controller.cost: [thesis, thesis, thesis, operator, thesis, thesis, thesis, operator]
seeds: [1]
