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
  # 0.1 m instead of 0.01 m: a third of the refinement's radio time; with a fixed heading scale
  # of 14, team ATE 0.126 m (0.01 m: 0.134 m; with the log's heading sigmas both within 1 mm).
  same_landmark_sigma_m: 0.1
  min_shared_landmarks: 3
  min_shared_spread_m: 1.0
  # auto: each robot estimates the scale of its odometry heading covariance from its own graph
  # at the end of the mission (variance component estimation, noise_estimation.h), relative to
  # its odometry and landmark translations pooled, which keep the log's covariances. On MR.CLAM
  # 5a the robots find 138, 1 (robot 1: 47 landmark sightings leave its headings 2 degrees of
  # freedom of redundancy, too few, so the log's covariance stays), 691, 7.7e3 and 155: the
  # log's headings are overconfident next to its translations (pooled translation scales
  # 0.002-0.014, heading 1.5-69). Estimated separately, the landmark scale runs to 1e-4-2e-3 (a
  # pose seeing one landmark can fit it exactly) and odometry translation to 0.3-1.8: only the
  # pooled ratio is applied. Team ATE 0.129 m (a fixed 14: 0.126 m; the log's sigmas: 0.223 m;
  # dead reckoning 0.142 m), alone 0.120 m (14: 0.109 m). Scales per robot: report.json
  # noise_scales, robotK/mission.json.
  odometry_rotation_variance_scale: auto
pyfg:
  clock_step_s: 0.2
  tail_s: 2.0
  share_period_s: 2.0
