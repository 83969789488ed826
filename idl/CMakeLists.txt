# idl: DDS wire types. fastddsgen turns each .idl into C++ at build time (never committed)
# under <build>/idl/gen/rendezvous/msg/, compiled into rendezvous_idl. Include them as
# <rendezvous/msg/solverPubSubTypes.h>, and only from the .cpp files that talk DDS.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(RENDEZVOUS_IDL_FILES common solver detections keyframes object_map condensed local_map status loop_closure point_cloud
    clock link_status camera_info team cloud_chunk export object_models)
set(idl_gen_root "${CMAKE_CURRENT_BINARY_DIR}/gen")
set(idl_gen_dir "${idl_gen_root}/rendezvous/msg")
# fastddsgen does not create its -d folder.
file(MAKE_DIRECTORY "${idl_gen_dir}")

set(idl_sources "")
set(idl_outputs "")
foreach(name IN LISTS RENDEZVOUS_IDL_FILES)
  list(APPEND idl_sources "${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl")
  list(APPEND idl_outputs
    "${idl_gen_dir}/${name}.h" "${idl_gen_dir}/${name}.cxx"
    "${idl_gen_dir}/${name}PubSubTypes.h" "${idl_gen_dir}/${name}PubSubTypes.cxx")
endforeach()

# One command for all files: fastddsgen regenerates included files (common.idl) with every
# includer, so per-file commands would race on common.* in a parallel build.
add_custom_command(
  OUTPUT ${idl_outputs}
  COMMAND "${FASTDDSGEN_EXECUTABLE}" -replace -d "${idl_gen_dir}" -I "${CMAKE_CURRENT_SOURCE_DIR}"
          ${idl_sources} > "${CMAKE_CURRENT_BINARY_DIR}/fastddsgen.log"
  DEPENDS ${idl_sources}
  COMMENT "fastddsgen: generating C++ for ${RENDEZVOUS_IDL_FILES}"
  VERBATIM)

set(idl_cxx "")
foreach(file IN LISTS idl_outputs)
  if(file MATCHES "\\.cxx$")
    list(APPEND idl_cxx "${file}")
  endif()
endforeach()

add_library(rendezvous_idl ${idl_cxx})
# Generated code is not ours to warn about.
set_source_files_properties(${idl_cxx} PROPERTIES COMPILE_OPTIONS "-w")
target_include_directories(rendezvous_idl PUBLIC $<BUILD_INTERFACE:${idl_gen_root}>)
target_link_libraries(rendezvous_idl PUBLIC fastrtps fastcdr)
install(TARGETS rendezvous_idl LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

# Hand-written conversions of the common IDL fields (Pose_, upper triangles) and of the shared
# interface types (CameraInfo_), for DDS .cpp files.
add_library(rendezvous_idl_conversions
  conversions/common_conversions.cpp
  conversions/camera_info_conversions.cpp
  conversions/graph_conversions.cpp)
target_include_directories(rendezvous_idl_conversions PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/conversions/include>)
target_link_libraries(rendezvous_idl_conversions PUBLIC rendezvous_idl rendezvous_interfaces Eigen3::Eigen)
install(TARGETS rendezvous_idl_conversions LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)

if(BUILD_TESTING)
  rendezvous_add_test(idl_conversions_test SOURCES conversions/test/camera_info_conversions_test.cpp
    conversions/test/graph_conversions_test.cpp
    LIBS rendezvous_idl_conversions)
endif()
