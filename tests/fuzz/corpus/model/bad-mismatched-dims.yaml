format: trike/1
kind: state_space
A: [[-1, 0], [0, -2]]
B: [[1], [0]]
C: [[1, 0]]
D: [[0, 0]]
