# Object discovery benchmark on mOSD scenes: recall and precision at IoU 0.5, time per frame,
# memory. The matcher is a small library (the discovery tests score mOSD scenes with it too).
add_library(discovery_eval segment_match.cpp)
target_include_directories(discovery_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(discovery_eval PUBLIC discovery_core)

add_executable(rendezvous_bench_discovery bench_discovery.cpp)
target_link_libraries(rendezvous_bench_discovery PRIVATE discovery_eval discovery_core rendezvous_interfaces
  rendezvous_command_line)
install(TARGETS rendezvous_bench_discovery RUNTIME DESTINATION bin)

if(BUILD_TESTING)
  # Fails when recall or precision < 0.9 (time and memory are printed only). Uses
  # $RENDEZVOUS_DATA when set at test time, else the default data folder.
  add_test(NAME bench_discovery_mosd
    COMMAND sh -c "exec \"$0\" --data \"\${RENDEZVOUS_DATA:-$1}\" --runs 5"
            $<TARGET_FILE:rendezvous_bench_discovery> ${RENDEZVOUS_DEFAULT_DATA})
endif()
