format: trike/1
kind: second_order
M: [[1, 0], [0, 1]]
K: [[4, 0], [0, 9]]
damping: [[1, 0], [0, 1]]
