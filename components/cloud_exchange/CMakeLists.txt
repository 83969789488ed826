# cloud_exchange: the point-cloud baseline of the object exchange. cloud_exchange_core (voxel
# filter, chunking, pacing, reassembly) has no DDS; cloud_exchange_component is the adapter.
add_library(cloud_exchange_core src/voxel_filter.cpp src/cloud_transfer.cpp)
target_include_directories(cloud_exchange_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(cloud_exchange_core PUBLIC rendezvous_interfaces Eigen3::Eigen)
install(TARGETS cloud_exchange_core LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

add_library(cloud_exchange_component src/cloud_exchange_component.cpp src/chunk_conversions.cpp)
target_link_libraries(cloud_exchange_component PUBLIC cloud_exchange_core
  PRIVATE clock_follower rendezvous_dds rendezvous_idl rendezvous_idl_conversions)
install(TARGETS cloud_exchange_component LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

if(BUILD_TESTING)
  rendezvous_add_test(cloud_exchange_core_test
    SOURCES test/voxel_filter_test.cpp test/cloud_transfer_test.cpp LIBS cloud_exchange_core radio_core)
  # The wire type against the core's size arithmetic (no DDS traffic).
  rendezvous_add_test(cloud_exchange_idl_test SOURCES test/chunk_idl_test.cpp src/chunk_conversions.cpp
    LIBS cloud_exchange_core rendezvous_idl)
  target_include_directories(cloud_exchange_idl_test PRIVATE src)
endif()
