# object_matching: two robots without known models on TUM fr3/cabinet (VO per half, object
# models, object-object match, team graph solved centralized and by Distributed Gauss-Seidel).
add_executable(rendezvous_bench_two_robots bench_two_robots.cpp two_robots.cpp)
target_link_libraries(rendezvous_bench_two_robots PRIVATE frontend_core discovery_core objects_core objects_match
                      optimizer_core map_export_core rendezvous_eval rendezvous_interfaces)
install(TARGETS rendezvous_bench_two_robots RUNTIME DESTINATION bin)

# What the benchmark measures and the scores behind its defaults: README.md.
if(BUILD_TESTING)
  # Fails unless the two cabinet models match, robot 1's frame in robot 0's is within the
  # thresholds of the ground truth, and every wrong object is rejected. Exits 77 (skipped)
  # when the dataset is missing (fails under CI=true). RENDEZVOUS_DATA wins at test time.
  add_test(NAME bench_two_robots_cabinet
    COMMAND rendezvous_bench_two_robots --out ${CMAKE_CURRENT_BINARY_DIR}/bench_two_robots_out
            --max-relative-m 0.15 --max-relative-deg 5)
  set_tests_properties(bench_two_robots_cabinet PROPERTIES
    ENVIRONMENT "RENDEZVOUS_DATA_DEFAULT=${RENDEZVOUS_DEFAULT_DATA}"
    SKIP_RETURN_CODE 77
    TIMEOUT 600
    LABELS bench)
endif()
