# A built-in 4-robot grid world; each robot's radio sends at most 10 kB/s.
experiment:
  name: grid_radio_10kBps
  dataset: grid
  robots: 4
  grid_side: 4
  seed: 1
  domain_base: 5
  timeout_s: 300
radio:
  bytes_per_second: 10000
  period_ms: 100
optimizer:
  method: dgs
