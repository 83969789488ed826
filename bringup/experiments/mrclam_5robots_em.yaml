# MR.CLAM 5a without landmark ids (player.strip_ids: true): each robot associates its own
# sightings by probabilistic data association (Bowman et al. ICRA 2017), expectation
# maximisation over soft association weights (mapper.association: em; hard: the maximum-
# likelihood Hungarian baseline; nearest: nearest landmark within association_distance_m).
# bringup/scripts/compare_mrclam_association.sh runs the three and prints their scores
# (report.json landmarks.association_accuracy, landmarks.count, position_rmse_m, summary.ate_m).
experiment:
  name: mrclam_5robots_em
  # Under RENDEZVOUS_DATA (a folder holding one .pyfg file, or the file itself).
  dataset: multi_robot/mrclam
  domain_base: 85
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
  # Observations without landmark ids: no inter-robot constraints either (those need ids).
  strip_ids: true
mapper:
  association: em
  association_distance_m: 0.5
  semantic:
    # Solve after every 10 keyframes, the E steps over the last 30; a full solve at the end.
    solve_every_keyframes: 10
    solve_window_keyframes: 30
    # The log declares 0.5 m per axis for every sighting, while its 15 landmarks stand in
    # clusters 0.2 m apart: at that noise no association can tell them apart. 0.04: 0.1 m.
    sighting_variance_scale: 0.04
    # The log's headings are overconfident (see odometry_rotation_variance_scale below).
    odometry_rotation_variance_scale: 14
    slam:
      # Below the clusters' 0.2 m spacing: two landmarks of a cluster are not merged.
      merge_distance_m: 0.1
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
