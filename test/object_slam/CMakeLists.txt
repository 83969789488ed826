# object_slam_core on the simulator's object world, in one process: the robots' code never
# links the simulator, so the tests that need its world live here.
rendezvous_add_test(object_slam_sim_test
  SOURCES landmark_mapper_sim_test.cpp map_alignment_sim_test.cpp symmetry_sim_test.cpp
  LIBS object_slam_core simulator_core optimizer_core)
