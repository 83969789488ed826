# clock: the experiment's simulated clock in lockstep. clock_core (ticks, phases, who has
# acknowledged) has no DDS; clock_component is the `clock` component and the ClockFollower
# that other components use to act on ticks.
add_library(clock_core src/lockstep.cpp)
target_include_directories(clock_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(clock_core PUBLIC rendezvous_interfaces)
install(TARGETS clock_core LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

# Components that act on the clock link clock_follower; only the container links the `clock`
# component itself (whole, for its registration).
add_library(clock_follower src/clock_follower.cpp)
target_link_libraries(clock_follower PUBLIC clock_core PRIVATE rendezvous_dds rendezvous_idl)
add_library(clock_component src/clock_component.cpp)
target_link_libraries(clock_component PUBLIC clock_core PRIVATE rendezvous_dds rendezvous_idl)
install(TARGETS clock_follower clock_component LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

if(BUILD_TESTING)
  rendezvous_add_test(clock_core_test SOURCES test/lockstep_test.cpp LIBS clock_core)
  rendezvous_add_test(clock_dds_test SOURCES test/clock_dds_test.cpp
    LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,clock_component>" clock_follower rendezvous_dds)
endif()
