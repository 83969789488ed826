# The main job with local maps instead of object lists (Lazaro et al., IROS 2013, Sec. IV-B/C):
# while in range, robots send their last keyframes with the objects measured there (samples of
# at most 1400 bytes); the lower id of a pair aligns them robustly through a pool of candidate
# edges, and the accepted candidates become pose-pose inter-robot constraints.
experiment:
  name: objects_local_maps_4robots
  dataset: objects
  robots: 4
  seed: 1
  domain_base: 20
  timeout_s: 900
radio:
  bytes_per_second: 10000
  period_ms: 100
optimizer:
  # After the mission: each team's graph, the two stages and then the refinement to the
  # centralized optimum, over DDS.
  method: dgs-refine
  max_inner_iterations: 100
simulator:
  num_robots: 4
  hub_visits: 2
objects:
  exchange: local_maps
  speedup: 0
  octomap_resolution_m: 0.1
mapper:
  association_distance_m: 1.0
alignment:
  min_inliers: 3
local_maps:
  nodes: 40
  min_objects: 2
# The online team runs during the mission (components/optimizer team_optimizer). The robots
# meet for about 10 s at a time; Jacobi rounds (all robots at once) cost one radio hop each where
# a Gauss-Seidel round costs one hop per robot, so a team of four finishes within a meeting.
# A team's first run does the two stages (one Gauss-Newton pass) and then the refinement
# (distributed Newton steps, its team-wide sums sent over the radio like the iterates) to the
# centralized optimum; later runs start from the robots' last estimates (team.warm_start).
team_optimizer:
  jacobi: true
  # The pose stage only has to bring the estimate near the optimum: the refinement finishes.
  pose_tolerance: 1.0
  refine: true
  # A relative cost change of 1e-6 is far inside the ATE ratio 1.01 to the centralized optimum
  # and saves the last Newton steps, which a short meeting may not leave time for.
  refine_relative_tolerance: 1.0e-6
  # Truncated conjugate gradients: a shared object whose yaw nothing observes (symmetric
  # classes) leaves the Newton system nearly singular, and an exact solve can take thousands
  # of iterations (three radio exchanges each) for no change in cost.
  max_inner_iterations: 30
