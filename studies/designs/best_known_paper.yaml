# The best-known feasible design of studies/paper.yaml (the paper's printed physics, LI-900 everywhere),
# 3,407.33 kg. Found on 2026-12-23: `rvw run studies/paper.yaml --set seed=5` with the compass's epsilon
# level at 0.05 (1,500 refinement evaluations; 3,415.00 kg), then benchmarks/refine_best.py (step 0.02,
# 1,519 evaluations) to 3,407.33 kg. Two further compass searches from it found nothing lighter: 482
# evaluations at step 0.02 under Deb's rules, and 1,507 at step 0.25 with --epsilon 0.03. So it is a local
# optimum of the compass. Wall 1,760.0 K and inner face 422.0 K are both on their limits. On their lower
# bounds: l2, h1, f3, q1, ss, zw, tw, tps_knee_station. On their upper bounds: k1, k3, c3, rn, alpha_deg,
# gamma0_deg. SI units, degrees for the angles (the YAML edge).
# The previous best-known design (2026-12-20, 3,417.77 kg) is 0.3 % heavier.
# Evaluate it: rvw evaluate studies/paper.yaml --design studies/designs/best_known_paper.yaml
l1: 4.893603515624999
l2: 0.6
k0: 0.65
k1: 2.0
k2: 0.99
k3: 0.4
k4: 0.8921427339148242
c1: 0.28446875
c2: 0.5966784327682058
c3: 0.85
c4: 0.699375
h1: 0.05
p1: 0.6921484375
rn: 0.3
f3: 0.2
q1: 1.5
sw: 0.07531249999999999
ss: 2.0
zw: 0.1
tw: 0.2
tps_nose_m: 0.14014206866003193
tps_knee_m: 0.09925113167496497
tps_aft_m: 0.08405447248728187
tps_knee_station: 0.05
tps_leeward_ratio: 0.674390678962742
alpha_deg: 42.0
gamma0_deg: -0.5
