# A unit-mass oscillator q'' + c q' + 4 q = w: unstable exactly when the damping c = C.1.1 is
# negative (Re lambda = -c/2), at every speed. With c ~ normal(m, s) the probability of
# instability is Phi(-m/s) (tests/test_sweep.c, the Monte Carlo study's closed form).
format: trike/1
kind: second_order
name: Damped oscillator
speed: 1.0
coordinates: [q]
inputs: [w]
M: [[1.0]]
C: [[0.5]]
K: [[4.0]]
