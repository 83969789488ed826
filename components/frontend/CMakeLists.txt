# frontend: the RGB-D front-end (dataset player, ORB + PnP visual odometry, depth back-projection,
# object landmarks from 2D detections). frontend_core has no DDS; OpenCV is a private dependency
# behind two .cpp files (image_io.cpp, visual_odometry.cpp).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs features2d calib3d)

add_library(frontend_core
  src/image.cpp
  src/image_io.cpp
  src/dataset_player.cpp
  src/visual_odometry_params.cpp
  src/visual_odometry.cpp
  src/depth_icp.cpp
  src/backprojection.cpp
  src/centroid_landmarks.cpp
  src/pipeline.cpp
  src/rgbd_player.cpp
)
target_include_directories(frontend_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(frontend_core PUBLIC rendezvous_interfaces Eigen3::Eigen
                      PRIVATE opencv_core opencv_imgcodecs opencv_features2d opencv_calib3d)
install(TARGETS frontend_core LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

# The `rgbd_player` component: one robot's share of a recorded RGB-D sequence on the lockstep
# clock (camera, clouds, detections, keyframes with the visual odometry).
add_library(frontend_component src/rgbd_player_component.cpp)
target_link_libraries(frontend_component PUBLIC frontend_core rendezvous_dds rendezvous_interfaces
  PRIVATE clock_follower rendezvous_idl rendezvous_idl_conversions)
install(TARGETS frontend_component LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

if(BUILD_TESTING)
  # The cabinet test scores VO with eval's ATE (a test-only link).
  rendezvous_add_test(frontend_test
    SOURCES
      test/dataset_player_test.cpp
      test/visual_odometry_test.cpp
      test/backprojection_test.cpp
      test/centroid_landmarks_test.cpp
      test/cabinet_test.cpp
      test/rgbd_player_test.cpp
    LIBS frontend_core rendezvous_eval)
  # The component over in-process DDS with the lockstep clock (linked whole: registration).
  rendezvous_add_test(rgbd_player_component_test
    SOURCES test/rgbd_player_component_test.cpp
    LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,frontend_component,clock_component>" frontend_core
         clock_follower rendezvous_dds rendezvous_idl)
endif()
