# vo: the RGB-D front-end on TUM fr3/cabinet (ATE / RPE, timing, the cabinet landmark, maps).
add_executable(rendezvous_bench_vo vo_benchmark.cpp)
target_link_libraries(rendezvous_bench_vo PRIVATE frontend_core map_export_core rendezvous_eval
                      rendezvous_interfaces rendezvous_command_line)
target_compile_definitions(rendezvous_bench_vo PRIVATE
  RENDEZVOUS_DEFAULT_DATA="${RENDEZVOUS_DEFAULT_DATA}")
install(TARGETS rendezvous_bench_vo RUNTIME DESTINATION bin)

if(BUILD_TESTING)
  # Runs the benchmark into a fresh folder; --check reads every output back (the TUM
  # trajectory, map.bt, objects.json) and fails above --max-ate. Exit code 77 (no data): skip.
  add_test(NAME bench_vo_cabinet
    COMMAND rendezvous_bench_vo --out ${CMAKE_CURRENT_BINARY_DIR}/bench_vo_cabinet_out
            --max-ate 0.25 --check)
  set_tests_properties(bench_vo_cabinet PROPERTIES
    ENVIRONMENT "RENDEZVOUS_DATA_DEFAULT=${RENDEZVOUS_DEFAULT_DATA}"
    SKIP_RETURN_CODE 77
    TIMEOUT 300
    LABELS bench)
endif()
