# rendezvous_dds: the one Fast DDS wrapper (participant on the localhost-only profile, typed RAII
# writers and readers). participant.h / topics.h are DDS-free; endpoints.h is for DDS-using .cpp.
set(RENDEZVOUS_QOS_SOURCE_FILE "${PROJECT_SOURCE_DIR}/bringup/qos/rendezvous_qos.xml")
set(RENDEZVOUS_QOS_INSTALL_FILE "${CMAKE_INSTALL_PREFIX}/share/rendezvous/qos/rendezvous_qos.xml")

add_library(rendezvous_dds
  src/participant.cpp
  src/endpoints.cpp
  src/counting_transport.cpp
  src/fault_transport.cpp
  src/security.cpp
)
target_include_directories(rendezvous_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# OpenSSL (the library of Fast DDS's security plugins) checks the security files first, so that
# an error names the file.
find_package(OpenSSL REQUIRED)
target_link_libraries(rendezvous_dds PUBLIC rendezvous_interfaces PRIVATE fastrtps fastcdr
  OpenSSL::Crypto)
target_compile_definitions(rendezvous_dds PRIVATE
  RENDEZVOUS_QOS_SOURCE_FILE="${RENDEZVOUS_QOS_SOURCE_FILE}"
  RENDEZVOUS_QOS_INSTALL_FILE="${RENDEZVOUS_QOS_INSTALL_FILE}")
install(TARGETS rendezvous_dds LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)
install(FILES "${RENDEZVOUS_QOS_SOURCE_FILE}" DESTINATION share/rendezvous/qos)

if(BUILD_TESTING)
  rendezvous_add_test(dds_wrapper_test SOURCES test/wrapper_test.cpp
    LIBS rendezvous_dds rendezvous_idl fastrtps GTest::gmock)
  rendezvous_add_test(dds_security_test SOURCES test/security_test.cpp
    LIBS rendezvous_dds rendezvous_idl fastrtps GTest::gmock)
  rendezvous_add_test(dds_wire_count_test SOURCES test/wire_count_test.cpp
    LIBS rendezvous_dds rendezvous_idl GTest::gmock)
  rendezvous_add_test(dds_wire_faults_test SOURCES test/wire_faults_test.cpp
    LIBS rendezvous_dds rendezvous_idl GTest::gmock)
endif()
