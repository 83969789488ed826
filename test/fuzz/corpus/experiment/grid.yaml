experiment:
  name: dm4
  dataset: grid
  robots: 4
  grid_side: 3
  seed: 2
  domain_base: 10
  timeout_s: 60
radio:
  bytes_per_second: 20000
  period_ms: 50
  loss: 0.1
  rendezvous:
    - {start_s: 0, end_s: 5}
optimizer:
  method: dgs-refine
