format: trike/1
kind: second_order
M: [[1, 0], [0, 1]]
C: {-1: [[1, 0], [0, 1]]}
