# x1 grows as e^(10 t) and overflows near t = 71 s; x2 = 1 - e^-t is stable and uncoupled (issue 29 item 8)
format: trike/1
kind: state_space
A: [[10, 0], [0, -1]]
B: [[1], [1]]
