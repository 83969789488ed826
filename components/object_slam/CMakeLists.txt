# object_slam: one robot's object-level map (landmarks of known classes, pose-object factors)
# and inter-robot loop closures through objects (robust map alignment of object lists).
# object_slam_core is DDS-free and PCL-free; the components that feed it live in src/*_component.cpp.
add_library(object_slam_core
  src/symmetry.cpp
  src/landmark_mapper.cpp
  src/map_alignment.cpp
  src/point_landmark_mapper.cpp
  src/point_semantic_association.cpp
  src/object_semantic_association.cpp
  src/noise_estimation.cpp
  src/local_maps.cpp
  src/local_map_messages.cpp
)
target_include_directories(object_slam_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Public: LandmarkMapper::Optimize returns the solver's Summary; PointSemanticAssociation holds
# association_core's SemanticSlam.
target_link_libraries(object_slam_core PUBLIC rendezvous_interfaces optimizer_core association_core
  Eigen3::Eigen)
install(TARGETS object_slam_core LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

if(BUILD_TESTING)
  # Self-made fixtures; on the generated world: test/object_slam.
  rendezvous_add_test(object_slam_test
    SOURCES
      test/symmetry_test.cpp
      test/landmark_mapper_test.cpp
      test/map_alignment_test.cpp
      test/point_landmark_mapper_test.cpp
      test/point_semantic_association_test.cpp
      test/object_semantic_association_test.cpp
      test/noise_estimation_test.cpp
      test/local_maps_test.cpp
    LIBS object_slam_core optimizer_core)
endif()

# The object mapper component (DDS, PCL through objects_core).
if(TARGET objects_core)
  add_library(object_slam_component src/mapper_component.cpp src/object_conversions.cpp)
  target_link_libraries(object_slam_component PUBLIC rendezvous_interfaces
    PRIVATE object_slam_core objects_core radio_core clock_follower rendezvous_dds rendezvous_idl rendezvous_idl_conversions)
  install(TARGETS object_slam_component LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)
  if(BUILD_TESTING)
    rendezvous_add_test(object_conversions_test
      SOURCES test/object_conversions_test.cpp src/object_conversions.cpp
      LIBS object_slam_core rendezvous_idl rendezvous_idl_conversions)
    target_include_directories(object_conversions_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  endif()
endif()

# The point-landmark mapper component (DDS; no PCL): the mapper of the PyFG logs (pyfg_player).
add_library(point_mapper_component src/point_mapper_component.cpp)
target_link_libraries(point_mapper_component PUBLIC rendezvous_interfaces
  PRIVATE object_slam_core radio_core clock_follower rendezvous_dds rendezvous_idl rendezvous_idl_conversions)
install(TARGETS point_mapper_component LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)
