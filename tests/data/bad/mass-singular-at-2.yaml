# M(u) = M0 + u M1 is singular at u = 2 m/s (M[1][1] = 1 - u/2): found while evaluating, not while reading
format: trike/1
kind: second_order
speed: 1
coordinates: [a, b]
inputs: [f]
M: {0: [[1, 0], [0, 1]], 1: [[-0.5, 0], [0, 0]]}
C: [[0.3, 0], [0, 0.4]]
K: [[50, -10], [-10, 30]]
F: [[1], [0]]
