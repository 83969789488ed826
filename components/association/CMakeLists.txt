# association: probabilistic data association for semantic SLAM (Bowman et al. ICRA 2017):
# matrix permanents, the E step's association weights, and the EM loop over keyframe poses and
# point landmarks with a hard (Hungarian) baseline. association_core is DDS-free and PCL-free.
add_library(association_core
  src/permanent.cpp
  src/e_step.cpp
  src/measurement.cpp
  src/semantic_slam.cpp
  src/semantic_slam_params.cpp
  src/semantic_slam_m_step.cpp
)
target_include_directories(association_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(association_core PUBLIC rendezvous_interfaces Eigen3::Eigen
  PRIVATE rendezvous_cholmod)
install(TARGETS association_core LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

# Synthetic ambiguous scenes with ground truth, for the tests and the benchmark only.
add_library(association_synthetic STATIC src/synthetic_scene.cpp)
target_link_libraries(association_synthetic PUBLIC association_core)

if(BUILD_TESTING)
  rendezvous_add_test(association_test
    SOURCES
      test/permanent_test.cpp
      test/e_step_test.cpp
      test/measurement_test.cpp
      test/semantic_slam_test.cpp
    LIBS association_core association_synthetic)
endif()
