a: 1.5
b: [1, 2, 3]
c: {a: x, b: [a, b], c: true}
clock:
  step_s: 0.1
radio:
  bytes_per_second: 1000
player:
  dataset: x.pyfg
optimizer:
  jacobi: true
