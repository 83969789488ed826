# pyfg_player: plays a recorded PyFG log (MR.CLAM) as one robot's front-end. pyfg_player_core
# has no DDS (the playback: keyframes, odometry, point-landmark observations); the
# `pyfg_player` component publishes them on the robot's domain on the lockstep clock.
add_library(pyfg_player_core src/playback.cpp)
target_include_directories(pyfg_player_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(pyfg_player_core PUBLIC rendezvous_interfaces Eigen3::Eigen)
install(TARGETS pyfg_player_core LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

add_library(pyfg_player_component src/pyfg_player_component.cpp)
target_link_libraries(pyfg_player_component PUBLIC pyfg_player_core rendezvous_dds
  PRIVATE clock_follower rendezvous_idl rendezvous_idl_conversions)
install(TARGETS pyfg_player_component LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

if(BUILD_TESTING)
  rendezvous_add_test(pyfg_player_test SOURCES test/playback_test.cpp LIBS pyfg_player_core)
endif()
