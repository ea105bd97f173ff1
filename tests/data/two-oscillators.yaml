# Two uncoupled unit-mass oscillators with speed-dependent damping, a closed-form boundary
# for trike boundary (tests/test_design.c, docs/theory.md 13):
#   q1'' + c1(u) q1' + 4 q1 = w1,   c1(u) = u^2 - 6 u + P    (P = C.0.1.1, 5 here)
#   q2'' + c2(u) q2' + 9 q2 = w2,   c2(u) = 0.5 - 0.05 u
# Re lambda = -c/2 while |c| < 2 sqrt(k): oscillator 1 is unstable for (u - 3)^2 < 9 - P, a
# band that closes at the fold P = 9, u = 3 (critical speeds u = 3 -+ sqrt(9 - P)); oscillator 2
# above u = 10 whatever P. The curves cross where 3 + sqrt(9 - P) = 10: P = -40.
format: trike/1
kind: second_order
name: Two oscillators with speed-dependent damping
speed: 4.0
coordinates: [q1, q2]
inputs: [w1, w2]
M: [[1.0, 0.0], [0.0, 1.0]]
C:
  0: [[5.0, 0.0], [0.0, 0.5]]
  1: [[-6.0, 0.0], [0.0, -0.05]]
  2: [[1.0, 0.0], [0.0, 0.0]]
K: [[4.0, 0.0], [0.0, 9.0]]
