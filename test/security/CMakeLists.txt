# DDS Security end to end: a secured team, intruders, and the bytes on the wire (security_test.sh).
add_executable(security_probe security_probe.cpp)
target_link_libraries(security_probe PRIVATE rendezvous_dds rendezvous_idl rendezvous_command_line
  nlohmann_json::nlohmann_json)
add_executable(wire_capture wire_capture.cpp)
target_link_libraries(wire_capture PRIVATE rendezvous_command_line nlohmann_json::nlohmann_json)

# security_test(CASE DOMAIN_BASE): one security_test.sh case as a ctest (inside the private
# network namespace, as every DDS test). The intruders write in every partition, so their
# domains (base, base + 1, base + 100, base + 101) must be no other test's: 100..106, 200..206.
function(rendezvous_security_test test_case domain_base)
  add_test(NAME security_${test_case}
    COMMAND ${CMAKE_COMMAND} -E env RENDEZVOUS_BIN=$<TARGET_FILE:rendezvous>
            RENDEZVOUS_CONTAINER=$<TARGET_FILE:rendezvous_container>
            SECURITY_PROBE=$<TARGET_FILE:security_probe> WIRE_CAPTURE=$<TARGET_FILE:wire_capture>
            RENDEZVOUS_QOS_SOURCE=${PROJECT_SOURCE_DIR}/bringup/qos/rendezvous_qos.xml
            MAKE_CERTIFICATES=${PROJECT_SOURCE_DIR}/bringup/scripts/make_certificates.sh
            RENDEZVOUS_DATA_DEFAULT=${RENDEZVOUS_DEFAULT_DATA}
            bash ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh ${test_case} ${domain_base})
  set_tests_properties(security_${test_case} PROPERTIES TIMEOUT 400 SKIP_RETURN_CODE 77
    LABELS dds)
endfunction()

rendezvous_security_test(team 104)
rendezvous_security_test(bad_files 106)
rendezvous_security_test(condensed 100)
add_test(NAME security_probe_help COMMAND security_probe --help)
set_tests_properties(security_probe_help PROPERTIES PASS_REGULAR_EXPRESSION "security_probe --domain")
add_test(NAME wire_capture_help COMMAND wire_capture --help)
set_tests_properties(wire_capture_help PROPERTIES PASS_REGULAR_EXPRESSION "wire_capture --report")
