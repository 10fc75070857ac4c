# The best-known feasible design of studies/paper.yaml (the paper's printed physics, LI-900 everywhere),
# 3,389.75 kg. Found on 2026-12-23: `rvw run studies/paper.yaml --set seed=5` with the shipped search
# (epsilon levels and the model search step in the compass; 3,389.92 kg), then benchmarks/refine_best.py
# --step 0.02 --model-radii 0.5,1,2,4,8 (1,048 evaluations; it converged) to 3,389.75 kg. From it, 1,521
# evaluations at step 0.25 with --epsilon 0.03 and the model step found nothing lighter, so it is a local
# optimum of the compass. Wall 1,760.0 K and inner face 422.0 K are both on their limits. On or within
# 0.01 % of their lower bounds: l2, h1, f3, q1, ss, zw, tw, tps_knee_station; of their upper bounds: k1,
# k2, k3, k4, c2, c3, c4, p1, rn, alpha_deg, gamma0_deg. SI units, degrees for the angles (the YAML edge).
# The previous best-known designs (3,407.33 kg, earlier on 2026-12-23; 3,417.77 kg, 2026-12-20) are 0.5 %
# and 0.8 % heavier.
# Evaluate it: rvw evaluate studies/paper.yaml --design studies/designs/best_known_paper.yaml
l1: 4.55356019022456
l2: 0.6
k0: 0.57699658203125
k1: 1.99996875
k2: 0.9999941584616474
k3: 0.4
k4: 0.9
c1: 0.12469531250000003
c2: 0.5999921875
c3: 0.85
c4: 0.7
h1: 0.05
p1: 0.7
rn: 0.3
f3: 0.2
q1: 1.5
sw: 0.011636523437500003
ss: 2.0
zw: 0.10003125
tw: 0.2
tps_nose_m: 0.13805146484374997
tps_knee_m: 0.09829871486723783
tps_aft_m: 0.08520938829897359
tps_knee_station: 0.05
tps_leeward_ratio: 0.6812872306655261
alpha_deg: 42.0
gamma0_deg: -0.5000976562500004
