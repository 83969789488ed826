# Recognition benchmark: the PCL milk-carton scene and simulator worlds through objects_core.
add_executable(rendezvous_bench_recognition bench_recognition.cpp)
target_link_libraries(rendezvous_bench_recognition PRIVATE objects_core simulator_core
  rendezvous_command_line)
install(TARGETS rendezvous_bench_recognition RUNTIME DESTINATION bin)
if(BUILD_TESTING)
  # Fails when the milk carton is not found or a wrong model is accepted.
  add_test(NAME bench_recognition
    COMMAND rendezvous_bench_recognition --data ${RENDEZVOUS_DEFAULT_DATA} --keyframe-stride 6)
  set_tests_properties(bench_recognition PROPERTIES TIMEOUT 600
    ENVIRONMENT "RENDEZVOUS_DATA_DEFAULT=${RENDEZVOUS_DEFAULT_DATA}")
  # The acceptance table, small: upright alignment on 20 true detections per class of held-out
  # worlds must accept, within 5 cm and 10 deg, at least 45% (measured 64.6% over 1000 each).
  add_test(NAME bench_recognition_table
    COMMAND rendezvous_bench_recognition --no-milk --no-sim --per-class 20 --first-seed 101
      --keyframe-stride 1 --method upright --min-right 45)
  set_tests_properties(bench_recognition_table PROPERTIES TIMEOUT 300)
endif()
