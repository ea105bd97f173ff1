format: trike/1
kind: state_space
A: [[-1, 0], [0, .inf]]
B: [[1], [0]]
