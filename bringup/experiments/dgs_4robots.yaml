# Distributed Gauss-Seidel over DDS on distributed-mapper's 4-robot grid (from RENDEZVOUS_DATA).
experiment:
  name: dgs_4robots
  dataset: multi_robot/distributed_mapper/example_4robots
  domain_base: 0
  timeout_s: 120
radio:
  bytes_per_second: 0      # unlimited
optimizer:
  method: dgs
