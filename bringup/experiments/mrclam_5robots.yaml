# Real recorded data through the same component graph as the simulator: the five robots of
# UTIAS MR.CLAM (dataset 5a as a PyFG log, Leung et al. IJRR 2011) play their odometry and
# landmark sightings (15 landmarks of known identity) on the lockstep clock, share landmark lists
# over a 10 kB/s radio while in range, and optimise with Distributed Gauss-Seidel over DDS.
# `rendezvous run bringup/experiments/mrclam_5robots.yaml --dataset DIR` plays DIR's .pyfg file.
experiment:
  name: mrclam_5robots
  # Under RENDEZVOUS_DATA (a folder holding one .pyfg file, or the file itself).
  dataset: multi_robot/mrclam
  domain_base: 40
  timeout_s: 900
radio:
  bytes_per_second: 10000
  # range: links from a range model on the motion-capture positions (range_m); measured: from
  # the log's own EDGE_RANGE times, each keeping its pair's link up for measured_hold_s.
  links: range
  range_m: 2.0
  measured_hold_s: 1.0
optimizer:
  # After the mission: each team's graph, the two stages and then the refinement to the
  # centralized optimum, over DDS.
  method: dgs-refine
  # Truncated refinement: the same-landmark constraints are stiff next to the landmarks' free
  # orientations, and exact conjugate-gradient solves take thousands of radio exchanges (over
  # 20 minutes over DDS) for ATE changes far below 1%.
  refine_relative_tolerance: 1.0e-6
  max_refine_steps: 20
  max_inner_iterations: 60
player:
  # true: observations without landmark ids (the mapper associates by distance; no
  # inter-robot constraints then).
  strip_ids: false
mapper:
  association_distance_m: 0.5
  rotation_information: 1.0e-6
  # 0.1 m instead of 0.01 m: a third of the refinement's radio time; with the heading scale
  # below, team ATE 0.126 m (0.01 m: 0.134 m; with the log's heading sigmas both within 1 mm).
  same_landmark_sigma_m: 0.1
  min_shared_landmarks: 3
  min_shared_spread_m: 1.0
  # The log's odometry heading noise is overconfident: against the motion capture its normalised
  # innovation squared is 13.8 per factor, pooled over the five robots (robots 3-5: 12-64),
  # while the odometry and landmark translations are consistent with each other (0.012 and 0.022
  # per dof, both conservative). With the log's sigmas the optimum keeps the headings and bends
  # the trajectories at the landmarks: team ATE 0.223 m against 0.142 m for dead reckoning, the
  # same optimum when started from the motion capture. Scaled by the pooled 13.8 (rounded):
  # 0.126 m. Calibrated on this log's ground truth (a property of the log's noise model, not
  # re-fitted per run); 5: 0.150 m, 25: 0.121 m, 100: 0.124 m.
  odometry_rotation_variance_scale: 14
pyfg:
  clock_step_s: 0.2
  tail_s: 2.0
  share_period_s: 2.0
