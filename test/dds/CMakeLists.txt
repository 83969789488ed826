# DDS integration tests: real processes on loopback, each ctest on its own domain id (120..139;
# the wrapper's gtest uses 140..159) so concurrent tests never meet.
add_executable(dds_pingpong dds_pingpong.cpp)
target_link_libraries(dds_pingpong PRIVATE rendezvous_dds rendezvous_idl rendezvous_command_line)

set(dds_test_env
  PINGPONG=$<TARGET_FILE:dds_pingpong>
  RENDEZVOUS_QOS_FILE=${PROJECT_SOURCE_DIR}/bringup/qos/rendezvous_qos.xml)

# rendezvous_dds_test(NAME CASE DOMAIN): one dds_test.sh case as a ctest.
function(rendezvous_dds_test name test_case domain)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -E env ${dds_test_env}
            bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_test.sh ${test_case} ${domain})
  set_tests_properties(${name} PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS dds)
endfunction()

rendezvous_dds_test(dds_pingpong_loopback pingpong 120)
rendezvous_dds_test(dds_pingpong_large_samples large 121)
rendezvous_dds_test(dds_partitions_isolate partitions 122)
rendezvous_dds_test(dds_many_participants many 126)
rendezvous_dds_test(dds_flow_controller_named throttle-named 123)
rendezvous_dds_test(dds_flow_controller_legacy throttle-legacy 124)
rendezvous_dds_test(dds_netns_loopback_only netns 125)

add_test(NAME dds_pingpong_help COMMAND dds_pingpong --help)
set_tests_properties(dds_pingpong_help PROPERTIES PASS_REGULAR_EXPRESSION "dds_pingpong pub" LABELS dds)
add_test(NAME dds_serialized_sizes COMMAND dds_pingpong sizes)
set_tests_properties(dds_serialized_sizes PROPERTIES LABELS dds)
