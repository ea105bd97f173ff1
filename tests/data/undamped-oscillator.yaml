# x'' + 4 x = w, y = x: poles +-2i on the imaginary axis (the pole-zero map of a marginal channel)
format: trike/1
kind: state_space
name: undamped oscillator
A: [[0, 1], [-4, 0]]
B: [[0], [1]]
C: [[1, 0]]
D: [[0]]
