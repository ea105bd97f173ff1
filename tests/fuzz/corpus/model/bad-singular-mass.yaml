format: trike/1
kind: second_order
M:
  - [2, 1]
  - [4, 2]
K: [[4, 0], [0, 9]]
