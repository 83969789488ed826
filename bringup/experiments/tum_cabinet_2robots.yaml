# Recorded RGB-D through the same component graph as the simulator: TUM RGB-D fr3/cabinet
# (Sturm et al. IROS 2012; the keyframe layout of rgbd/tum_fr3_cabinet) split between two
# robots, robot 0 the first half of the frames and robot 1 the second half. Each robot plays its
# share through the visual odometry (rgbd_player), models the cabinet from its own keyframes
# (object_discovery, mode models: floor, segments, ObjectModeler; no known object model) and
# shares the model's compact descriptor and its first keyframe views over the radio
# (model_matcher); robot 0 matches the two models (candidates about the floor normal, object
# gate, verification in both robots' views), and the team optimises with Distributed
# Gauss-Seidel over DDS. `rendezvous run bringup/experiments/tum_cabinet_2robots.yaml
# --dataset DIR` plays DIR (TUM layout: rgb.txt, depth.txt, groundtruth.txt; or the keyframe
# layout) instead; the ground truth only scores the result and places the radios.
experiment:
  name: tum_cabinet_2robots
  dataset: rgbd/tum_fr3_cabinet
  domain_base: 60
  timeout_s: 900
radio:
  # Model descriptors (about 47 kB each time the model grew) and ten 160 x 120 depth views with
  # their segments (about 50 kB each) per robot: seconds at 100 kB/s.
  bytes_per_second: 100000
  # Range model on the true camera positions: the robots circle one cabinet, always in range.
  range_m: 10.0
optimizer:
  # The pose-object factors' ICP information is large next to the odometry's: the two stages
  # alone stop far from the optimum, the refinement reaches it.
  method: dgs-refine
rgbd:
  robots: 2
  frame_period_s: 1.0
  clock_step_s: 0.5
  tail_s: 4.0
  share_period_s: 2.0
player:
  cloud_stride: 2
  # The views keep depth to 6 m (the verification's free-space test); modelling stops at
  # discovery.max_depth_m.
  max_depth_m: 6.0
discovery:
  max_depth_m: 4.0
  # The model as it was built (1 cm voxels, about 8000 points, 47 kB): at 2 cm the object
  # gate's overlap of the right hypothesis falls below min_object_overlap (0.43 < 0.45 on the
  # benchmark's split) and the match is rejected.
  descriptor_voxel_m: 0.01
  descriptor_max_points: 8000
  view_stride: 4
  view_max_depth_m: 6.0
matcher: {}
