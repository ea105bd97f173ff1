# Whipple bicycle, benchmark parameters: M q'' + v C1 q' + (g K0 + v^2 K2) q = f,
# q = [roll, steer], f = [roll torque, steer torque], g = 9.81 m/s^2.
# Matrices from Meijaard, Papadopoulos, Ruina & Schwab, Proc. R. Soc. A 463 (2007), section 5;
# K below holds g*K0 (power 0) and K2 (power 2) of speed. K(power 0)[2][2] is
# 9.81 * -0.80329488458618 = -7.8803228177904258 (the copy in shared/reference/ has
# -7.880322717790426, a one-digit slip that moves the v = 0 eigenvalues by 7e-9 relative).
format: trike/1
kind: second_order
name: Benchmark bicycle (Meijaard et al. 2007)
speed: 5.0
coordinates: [roll, steer]
inputs: [T_roll, T_steer]
M:
  - [80.81722, 2.31941332208709]
  - [2.31941332208709, 0.29784188199686]
C:
  1:
    - [0.0, 33.86641391492494]
    - [-0.85035641456978, 1.68540397397560]
K:
  0:
    - [-794.1195, -25.501260323012443]
    - [-25.501260323012443, -7.8803228177904258]
  2:
    - [0.0, 76.59734589573222]
    - [0.0, 2.65431523794604]
