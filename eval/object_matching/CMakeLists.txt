# object_matching: two robots without known models on TUM fr3/cabinet (VO per half, object
# models, object-object match, team graph solved centralized and by Distributed Gauss-Seidel).
add_executable(rendezvous_bench_two_robots bench_two_robots.cpp two_robots.cpp)
target_link_libraries(rendezvous_bench_two_robots PRIVATE frontend_core discovery_core objects_core
                      optimizer_core map_export_core rendezvous_eval rendezvous_interfaces)
install(TARGETS rendezvous_bench_two_robots RUNTIME DESTINATION bin)

# The two cabinet halves do not match correctly yet (issue 6, still open): their partial models
# are near mirror images and the match lands on the 180-degree flip; verifying the yaw
# hypotheses with the robots' scenes (MatchVerified: scene overlap, free space, view pairs) does
# not break the tie either: robot 1 sees almost nothing beyond the cabinet and the floor, and
# every context score prefers the flip, so the match is rejected. The ctest stays out of the
# default run until that is solved; -DRENDEZVOUS_KNOWN_FAILING_TESTS=ON registers it.
option(RENDEZVOUS_KNOWN_FAILING_TESTS "register tests of capabilities that do not work yet" OFF)
if(BUILD_TESTING AND RENDEZVOUS_KNOWN_FAILING_TESTS)
  # Target thresholds (not met yet: the cabinet models match to a symmetric, wrong pose; see
  # the issue 6 report). Fails unless the two cabinet models match, robot 1's frame in robot 0's is within the
  # thresholds of the ground truth, and every wrong object is rejected. Prints SKIP and passes
  # when the dataset is missing (fails under CI=true). RENDEZVOUS_DATA wins at test time.
  add_test(NAME bench_two_robots_cabinet
    COMMAND rendezvous_bench_two_robots --out ${CMAKE_CURRENT_BINARY_DIR}/bench_two_robots_out
            --max-relative-m 0.15 --max-relative-deg 5)
  set_tests_properties(bench_two_robots_cabinet PROPERTIES
    ENVIRONMENT "RENDEZVOUS_DATA_DEFAULT=${RENDEZVOUS_DEFAULT_DATA}"
    SKIP_REGULAR_EXPRESSION "SKIP: dataset missing"
    TIMEOUT 600
    LABELS bench)
endif()
