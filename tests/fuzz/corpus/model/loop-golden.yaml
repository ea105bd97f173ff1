# L(s) = 25 / (s^3 + 10 s^2 + 10 s + 10) in controllable canonical form: the first case of
# margins-golden.json (MATLAB documentation: gm 3.6 at 3.1623 rad/s, pm 29.1104 deg at
# 1.7844 rad/s, delay margin 0.2847 s, closed loop stable).
format: trike/1
kind: state_space
name: golden loop 1
A: [[-10, -10, -10], [1, 0, 0], [0, 1, 0]]
B: [[1], [0], [0]]
C: [[0, 0, 25]]
D: [[0]]
inputs: [e]
outputs: [y]
