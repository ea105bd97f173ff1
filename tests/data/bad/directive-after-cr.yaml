format: trike/1
kind: second_order
M: [[1, 0],%%: 2007]
