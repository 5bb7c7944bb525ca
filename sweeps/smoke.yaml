# A sweep of flow-plant runs that takes about a minute on two cores (docs/sweeps.md):
#   bagflow sweep sweeps/smoke.yaml --out runs/smoke --jobs 2
# ch2-integrated under the heuristics and the node MPCs with its demand scaled; two seeds, so that
# aggregate.csv has n = 2 per group (the flow plant is deterministic: the two agree, the interval is 0).
name: smoke
combine: product
scenarios: [../scenarios/ch2-integrated.yaml]
plants: [flow]
controllers: [static, soa, lp, ilp]
demand_factors: 0.6:1.4:0.2
seeds: 1:2
