# The README's main job: four robots map the built-in object world (a room with chairs,
# tables, bins, boxes and cabinets), meet twice at the hub, exchange object lists over a
# 10 kB/s radio, and optimise their poses and objects with Distributed Gauss-Seidel over DDS.
experiment:
  name: objects_4robots
  dataset: objects
  robots: 4
  seed: 1
  domain_base: 10
  timeout_s: 900
radio:
  bytes_per_second: 10000
  period_ms: 100
optimizer:
  # After the mission: each team's graph, two stages then refinement, over DDS.
  method: dgs-refine
  # Beyond the paper's single Gauss-Newton pass: two more relinearized pose passes bring the
  # distributed estimate to the centralized optimum of the same graph (see DgsParams).
  pose_passes: 3
  # Object graphs have weakly observed directions (symmetric objects' yaw): converge further
  # than distributed-mapper's default 0.1 so the estimate matches the centralized solve.
  rotation_tolerance: 0.01
  pose_tolerance: 0.01
simulator:
  num_robots: 4
  hub_visits: 2
objects:
  speedup: 0
  octomap_resolution_m: 0.1
mapper:
  association_distance_m: 1.0
alignment:
  min_inliers: 3
# The online team runs during the mission (components/optimizer team_optimizer). The robots
# meet for about 10 s at a time; Jacobi rounds (all robots at once) cost one radio hop each where
# a Gauss-Seidel round costs one hop per robot, so a team of four finishes within a meeting.
# A team's first run does the two stages (one Gauss-Newton pass) and then the refinement
# (distributed Newton steps, its team-wide sums sent over the radio like the iterates) to the
# centralized optimum; later runs start from the robots' last estimates (team.warm_start).
team_optimizer:
  jacobi: true
  refine: true
  # A relative cost change of 1e-6 is far inside the ATE ratio 1.01 to the centralized optimum
  # and saves the last Newton steps, which a short meeting may not leave time for.
  refine_relative_tolerance: 1.0e-6
