# objects: known-model object pose estimation (segmentation of detections, FPFH + RANSAC + ICP
# alignment, object-object matching). objects_core has no DDS; PCL is a private dependency
# behind a few .cpp files (its headers are slow to compile).
# PCL by hand: PCLConfig's `features` component pulls in VTK (through pcl_2d), whose Debian 12
# config fails on a missing MPI::MPI_C target. We need only these headers and libraries.
find_path(OBJECTS_PCL_INCLUDE_DIR pcl/point_types.h PATH_SUFFIXES pcl-1.13 pcl-1.12 REQUIRED)
set(OBJECTS_PCL_LIBRARIES)
foreach(lib pcl_io pcl_registration pcl_features pcl_filters pcl_sample_consensus pcl_search
            pcl_kdtree pcl_octree pcl_common flann_cpp lz4)
  find_library(OBJECTS_${lib}_LIBRARY NAMES ${lib} REQUIRED)
  list(APPEND OBJECTS_PCL_LIBRARIES ${OBJECTS_${lib}_LIBRARY})
endforeach()

add_library(objects_core
  src/params.cpp
  src/point_index.cpp
  src/segmentation.cpp
  src/global_registration.cpp
  src/cloud_ops.cpp
  src/icp.cpp
  src/model_alignment.cpp
  src/pcd_io.cpp
  src/point_cloud_io.cpp
  src/catalogue.cpp
)
target_include_directories(objects_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(objects_core SYSTEM PRIVATE ${OBJECTS_PCL_INCLUDE_DIR})
target_link_libraries(objects_core PUBLIC rendezvous_interfaces Eigen3::Eigen
  PRIVATE ${OBJECTS_PCL_LIBRARIES})
install(TARGETS objects_core LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

# The object-object match without known models (candidates about the floor normal, overlap gate,
# verification in the robots' scenes): on discovery's models and the front-end's depth images.
add_library(objects_match src/unknown_object_match.cpp src/model_matcher.cpp)
target_link_libraries(objects_match PUBLIC objects_core discovery_core frontend_core
                      rendezvous_interfaces Eigen3::Eigen)
install(TARGETS objects_match LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

if(BUILD_TESTING)
  # Simulator clouds are test input only: objects_core does not link simulator_core.
  rendezvous_add_test(objects_test
    SOURCES
      test/segmentation_test.cpp
      test/model_alignment_test.cpp
      test/simulator_recognition_test.cpp
      test/milk_test.cpp
    LIBS objects_core simulator_core)
  rendezvous_add_test(objects_catalogue_test SOURCES test/catalogue_test.cpp LIBS objects_core)
  rendezvous_add_test(objects_match_test
    SOURCES test/unknown_object_match_test.cpp test/model_matcher_test.cpp LIBS objects_match)
endif()

# The model_matcher component (DDS adapter of ModelMatcher).
add_library(objects_component src/model_matcher_component.cpp)
target_link_libraries(objects_component PUBLIC objects_match discovery_conversions rendezvous_dds
  rendezvous_interfaces PRIVATE radio_core clock_follower rendezvous_idl rendezvous_idl_conversions)
install(TARGETS objects_component LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

if(BUILD_TESTING)
  # The component over in-process DDS on the clock (linked whole so that the registrations run).
  rendezvous_add_test(objects_component_test
    SOURCES test/model_matcher_component_test.cpp
    LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,objects_component,clock_component>" objects_match
         discovery_conversions clock_follower rendezvous_dds rendezvous_idl
         rendezvous_idl_conversions)
endif()
