# Fuzz harnesses of every reader of outside input: one LLVMFuzzerTestOneInput per input kind.
# With -DRENDEZVOUS_FUZZ=ON (clang; bringup/scripts/fuzz.sh) each is a libFuzzer binary
# fuzz_NAME with ASan and UBSan. In the normal build each is linked with replay_main.cpp instead
# and ctest's fuzz_replay_NAME replays its committed seeds (corpus/NAME) and every input that
# once crashed it (regressions/NAME).
add_library(rendezvous_fuzz_support STATIC fuzz_support.cpp)

# rendezvous_add_fuzzer(NAME [SOURCES ...] [LIBS ...] [INCLUDES ...]): fuzz_NAME.cpp and the
# extra sources, as fuzz_NAME (libFuzzer build) or fuzz_replay_NAME and its ctest test.
function(rendezvous_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
  set(dir ${CMAKE_CURRENT_SOURCE_DIR})
  if(RENDEZVOUS_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} fuzz_${name}.cpp ${ARG_SOURCES})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target fuzz_replay_${name})
    add_executable(${target} fuzz_${name}.cpp ${ARG_SOURCES} replay_main.cpp)
    set(inputs ${dir}/corpus/${name})
    if(EXISTS ${dir}/regressions/${name})
      list(APPEND inputs ${dir}/regressions/${name})
    endif()
    add_test(NAME ${target} COMMAND ${target} ${inputs})
    set_tests_properties(${target} PROPERTIES TIMEOUT 60)
  endif()
  set_target_properties(${target} PROPERTIES UNITY_BUILD OFF)
  target_include_directories(${target} PRIVATE ${dir} ${ARG_INCLUDES})
  target_link_libraries(${target} PRIVATE rendezvous_fuzz_support ${ARG_LIBS})
endfunction()

rendezvous_add_fuzzer(g2o LIBS rendezvous_interfaces)
rendezvous_add_fuzzer(csv LIBS rendezvous_interfaces)
rendezvous_add_fuzzer(pyfg LIBS pyfg_player_core rendezvous_interfaces)
rendezvous_add_fuzzer(params LIBS clock_core radio_core pyfg_player_core optimizer_core
  rendezvous_interfaces)
rendezvous_add_fuzzer(experiment SOURCES ${PROJECT_SOURCE_DIR}/bringup/src/experiment.cpp
  ${PROJECT_SOURCE_DIR}/bringup/src/netns_hosts.cpp
  INCLUDES ${PROJECT_SOURCE_DIR}/bringup/src LIBS optimizer_core rendezvous_interfaces)
# The PCD reader and the catalogue are compiled here with the PCL libraries they use (cache
# variables of components/objects), not the whole objects_core (registration, segmentation).
set(fuzz_objects ${PROJECT_SOURCE_DIR}/components/objects)
set(fuzz_pcd_sources ${fuzz_objects}/src/pcd_io.cpp ${fuzz_objects}/src/point_cloud_io.cpp)
set(fuzz_pcd_libs rendezvous_interfaces ${OBJECTS_pcl_io_LIBRARY} ${OBJECTS_pcl_common_LIBRARY})
rendezvous_add_fuzzer(pcd SOURCES ${fuzz_pcd_sources}
  INCLUDES ${fuzz_objects}/include ${OBJECTS_PCL_INCLUDE_DIR} LIBS ${fuzz_pcd_libs})
rendezvous_add_fuzzer(catalogue SOURCES ${fuzz_pcd_sources} ${fuzz_objects}/src/catalogue.cpp
  INCLUDES ${fuzz_objects}/include ${OBJECTS_PCL_INCLUDE_DIR} LIBS ${fuzz_pcd_libs})
# The IDL harness compiles the components' conversion files itself (with the few core files they
# call), so that it needs neither the DDS adapters nor the PCL- and CHOLMOD-heavy cores.
set(fuzz_components ${PROJECT_SOURCE_DIR}/components)
file(GLOB fuzz_component_includes LIST_DIRECTORIES true ${fuzz_components}/*/include)
rendezvous_add_fuzzer(idl
  SOURCES ${fuzz_components}/object_slam/src/object_conversions.cpp
          ${fuzz_components}/map_export/src/export_conversions.cpp
          ${fuzz_components}/cloud_exchange/src/chunk_conversions.cpp
          ${fuzz_components}/discovery/src/model_conversions.cpp
          ${fuzz_components}/discovery/src/keyframe_view.cpp
          ${fuzz_components}/discovery/src/model_descriptor.cpp
          ${fuzz_components}/discovery/src/object_modeler.cpp
  INCLUDES ${fuzz_components}/object_slam/src ${fuzz_components}/map_export/src
           ${fuzz_components}/cloud_exchange/src ${PROJECT_SOURCE_DIR}/interfaces/dds/include
           ${fuzz_component_includes}
  LIBS optimizer_conversions optimizer_core rendezvous_idl_conversions rendezvous_idl
       rendezvous_interfaces)
