# Condensed measurements over DDS (Lazaro et al., IROS 2013) on a built-in 4-robot grid world:
# each robot asks its peers for condensed graphs of the nodes its inter-robot edges reach,
# answers theirs in samples of at most 1400 bytes through a 10 kB/s radio, and optimises its
# own graph with them.
experiment:
  name: condensed_grid_4robots
  dataset: grid
  robots: 4
  grid_side: 4
  seed: 1
  domain_base: 80
  timeout_s: 120
radio:
  bytes_per_second: 10000
  period_ms: 100
optimizer:
  method: condensed
