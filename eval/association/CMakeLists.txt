# Probabilistic data association (association::SemanticSlam): E-step time and EM against hard
# association on synthetic ambiguous scenes.
add_executable(rendezvous_bench_association association_benchmark.cpp)
target_link_libraries(rendezvous_bench_association PRIVATE association_core association_synthetic
                      rendezvous_interfaces rendezvous_command_line)
install(TARGETS rendezvous_bench_association RUNTIME DESTINATION bin)

if(BUILD_TESTING)
  # Smoke test: --quick (100 E-step runs, 2 scenes of 40 keyframes); prints, asserts nothing.
  add_test(NAME bench_association_smoke COMMAND rendezvous_bench_association --quick
           --json ${CMAKE_CURRENT_BINARY_DIR}/bench_association_smoke.json)
  set_tests_properties(bench_association_smoke PROPERTIES TIMEOUT 120 LABELS bench)
endif()

# MR.CLAM without landmark ids, in process: nearest, EM and hard association, every robot alone.
add_executable(rendezvous_bench_mrclam_association mrclam_association_benchmark.cpp)
target_link_libraries(rendezvous_bench_mrclam_association PRIVATE object_slam_core pyfg_player_core
                      optimizer_core rendezvous_eval rendezvous_interfaces rendezvous_command_line)
install(TARGETS rendezvous_bench_mrclam_association RUNTIME DESTINATION bin)
