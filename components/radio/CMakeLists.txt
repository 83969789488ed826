# radio: the limited link between robots. radio_core (windows, loss, accounting) has no DDS;
# radio_component bridges the robot domain to the team domain.
add_library(radio_core src/link_model.cpp src/channel.cpp src/link_events.cpp)
target_include_directories(radio_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(radio_core PUBLIC rendezvous_interfaces Eigen3::Eigen)

add_library(radio_component src/radio_component.cpp src/mission_radio_component.cpp)
target_link_libraries(radio_component PUBLIC radio_core PRIVATE clock_follower rendezvous_dds rendezvous_idl)

if(BUILD_TESTING)
  rendezvous_add_test(radio_core_test
  SOURCES test/link_model_test.cpp test/channel_test.cpp test/link_events_test.cpp LIBS radio_core)
endif()
