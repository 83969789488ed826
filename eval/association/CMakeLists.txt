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

# The same comparison on the built-in simulator's object world (an easy and an ambiguous scene).
add_executable(rendezvous_bench_association_world world_benchmark.cpp)
target_link_libraries(rendezvous_bench_association_world PRIVATE association_core
                      association_synthetic simulator_core rendezvous_interfaces
                      rendezvous_command_line)
install(TARGETS rendezvous_bench_association_world RUNTIME DESTINATION bin)
if(BUILD_TESTING)
  add_test(NAME bench_association_world_smoke COMMAND rendezvous_bench_association_world --quick
           --json ${CMAKE_CURRENT_BINARY_DIR}/bench_association_world_smoke.json)
  set_tests_properties(bench_association_world_smoke PROPERTIES TIMEOUT 300 LABELS bench)
endif()

# Real detections (TUM fr3_long_office YOLO boxes, KITTI tracking parked cars): EM against hard.
add_library(association_real_data STATIC real_data.cpp)
target_include_directories(association_real_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(association_real_data PUBLIC association_core rendezvous_interfaces)
add_executable(rendezvous_bench_association_real association_real_benchmark.cpp)
target_link_libraries(rendezvous_bench_association_real PRIVATE association_real_data
                      association_core rendezvous_interfaces rendezvous_command_line)
install(TARGETS rendezvous_bench_association_real RUNTIME DESTINATION bin)

if(BUILD_TESTING)
  rendezvous_add_test(association_real_data_test SOURCES real_data_test.cpp
    LIBS association_real_data)
  # Smoke test on the real data: --quick (TUM first 600 frames every 10th, KITTI 0000 whole,
  # 154 frames); asserts nothing. Exits 77 (skipped) when the data is missing, fails under CI=true.
  add_test(NAME bench_association_real_smoke
    COMMAND rendezvous_bench_association_real --tum --kitti 0000 --quick
            --out ${CMAKE_CURRENT_BINARY_DIR}/bench_association_real_smoke)
  set_tests_properties(bench_association_real_smoke PROPERTIES
    ENVIRONMENT "RENDEZVOUS_DATA_DEFAULT=${RENDEZVOUS_DEFAULT_DATA}"
    SKIP_RETURN_CODE 77
    TIMEOUT 300
    LABELS bench)
endif()

# MR.CLAM without landmark ids, in process: nearest, EM and hard association, every robot alone.
add_executable(rendezvous_bench_mrclam_association mrclam_association_benchmark.cpp)
target_link_libraries(rendezvous_bench_mrclam_association PRIVATE object_slam_core pyfg_player_core
                      optimizer_core rendezvous_eval rendezvous_interfaces rendezvous_command_line)
install(TARGETS rendezvous_bench_mrclam_association RUNTIME DESTINATION bin)
