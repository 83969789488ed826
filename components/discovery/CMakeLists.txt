# discovery: object discovery in RGB-D clouds (support planes removed, the rest clustered into
# object candidates) and object modeling across keyframes (Choudhary et al., IROS 2014).
# discovery_core has no DDS; PCL is a private dependency behind src/pcd_io.cpp,
# src/plane_fit.cpp and src/clustering.cpp only (its headers are slow to compile).
# PCL by hand: Debian 12's PCLConfig pulls in VTK, whose config fails on a missing MPI::MPI_C
# target. We need only these headers and libraries.
find_path(DISCOVERY_PCL_INCLUDE_DIR pcl/point_types.h PATH_SUFFIXES pcl-1.13 pcl-1.12 REQUIRED)
set(DISCOVERY_PCL_LIBRARIES)
foreach(lib pcl_io pcl_sample_consensus pcl_search pcl_kdtree pcl_common flann_cpp lz4)
  find_library(DISCOVERY_${lib}_LIBRARY NAMES ${lib} REQUIRED)
  list(APPEND DISCOVERY_PCL_LIBRARIES ${DISCOVERY_${lib}_LIBRARY})
endforeach()

add_library(discovery_core
  src/discovery.cpp
  src/plane_fit.cpp
  src/clustering.cpp
  src/object_modeler.cpp
  src/keyframe_objects.cpp
  src/model_descriptor.cpp
  src/keyframe_view.cpp
)
target_include_directories(discovery_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(discovery_core SYSTEM PRIVATE ${DISCOVERY_PCL_INCLUDE_DIR})
target_link_libraries(discovery_core PUBLIC objects_core rendezvous_interfaces Eigen3::Eigen PRIVATE ${DISCOVERY_PCL_LIBRARIES})
install(TARGETS discovery_core LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

# The `object_discovery` component: Discover() on the robot's clouds, one ObjectDetection_ per
# segment on rt/rendezvous/discovered_objects.
# ObjectModelList_ / ObjectView_ conversions: object_discovery writes them, model_matcher
# (components/objects) reads them.
add_library(discovery_conversions src/model_conversions.cpp)
target_link_libraries(discovery_conversions PUBLIC discovery_core rendezvous_idl
  PRIVATE rendezvous_idl_conversions)
install(TARGETS discovery_conversions LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

add_library(discovery_component src/discovery_component.cpp)
target_link_libraries(discovery_component PUBLIC discovery_core discovery_conversions rendezvous_dds
  rendezvous_interfaces PRIVATE clock_follower rendezvous_idl rendezvous_idl_conversions)
install(TARGETS discovery_component LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

if(BUILD_TESTING)
  # The mOSD tests score segments with the benchmark's matcher (a test-only link).
  rendezvous_add_test(discovery_test
    SOURCES
      test/pcd_io_test.cpp
      test/discovery_test.cpp
      test/object_modeler_test.cpp
      test/keyframe_objects_test.cpp
      test/model_descriptor_test.cpp
      test/mosd_test.cpp
    LIBS discovery_core discovery_eval)
  # The component over in-process DDS (linked whole so that its registration runs).
  rendezvous_add_test(discovery_component_test
    SOURCES test/discovery_component_test.cpp test/discovery_models_test.cpp
    LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,discovery_component>" discovery_core rendezvous_dds rendezvous_idl
         rendezvous_idl_conversions)
endif()

if(BUILD_TESTING)
  # rgbd_player -> object_discovery (mode models) on the lockstep clock over in-process DDS on
  # the first fr3/cabinet frames (about a minute; needs the dataset: skipped without it, fails
  # under CI=true). Its own executable so that the short suites stay short.
  add_executable(discovery_cabinet_test test/discovery_cabinet_test.cpp)
  target_link_libraries(discovery_cabinet_test PRIVATE
    "$<LINK_LIBRARY:WHOLE_ARCHIVE,discovery_component,frontend_component,clock_component>"
    discovery_core frontend_core clock_follower rendezvous_dds rendezvous_idl
    rendezvous_idl_conversions rendezvous_test_support GTest::gtest GTest::gtest_main)
  add_test(NAME discovery_cabinet_test COMMAND discovery_cabinet_test)
  set_tests_properties(discovery_cabinet_test PROPERTIES
    ENVIRONMENT "RENDEZVOUS_DATA_DEFAULT=${RENDEZVOUS_DEFAULT_DATA}"
    TIMEOUT 600 LABELS long)
endif()
