# Probabilistic data association on the object world over DDS (Bowman et al. ICRA 2017): two
# robots map an 8 m room where each class stands three times, same-class objects a few metres apart
# or less, and the detector reports many false positives; each object mapper associates its
# keyframes' boxes with SemanticSlam's EM (mapper.association: em; hard and nearest are the
# baselines). The robots meet once at the hub and exchange object lists.
experiment:
  name: objects_ambiguous_em
  dataset: objects
  robots: 2
  seed: 2
  domain_base: 67
  timeout_s: 900
simulator:
  num_robots: 2
  room_x_m: 8
  room_y_m: 8
  hub_visits: 1
  objects_per_class: 3
  object_clearance_m: 0.2
  detector:
    false_positive_rate: 0.3
objects:
  speedup: 0
mapper:
  association: em
alignment:
  min_inliers: 3
