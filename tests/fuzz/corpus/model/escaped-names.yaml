format: trike/1
kind: state_space
name: "output names that JSON must escape, the way libfyaml does (tests/test_cli.c)"
A: [[-1]]
B: [[1]]
C: [[1], [1], [1], [1], [1], [1], [1], [1]]
D: [[0], [0], [0], [0], [0], [0], [0], [0]]
inputs: ["in"]
outputs: ["a\x01b", "c\x1fd", "e\x7fz", "f\u00a0g", "h\U0001F600", "plain\u00e9", "q\"x\u00a0", "r\x01\x08\u2028\u0085\ufeff"]
