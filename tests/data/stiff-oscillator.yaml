format: trike/1
kind: state_space
name: stiff plus oscillator
# a decoupled mode at -1e10 beside an oscillator whose damping -0.005 + 0.001 u crosses zero at
# u = 5: the stiff mode widens the rounding level to 1.4e-4, so fine grids put points within it
# on both sides of the crossing (tests/test_sweep.c, test_stiff_damping)
A:
  0: [[-1e10, 0, 0], [0, -0.005, 2], [0, -2, -0.005]]
  1: [[0, 0, 0], [0, 0.001, 0], [0, 0, 0.001]]
B: [[1], [1], [0]]
C: [[0, 1, 0]]
D: [[0]]
