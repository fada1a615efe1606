add_library(phenorig_util STATIC util/result.cpp util/toml_reader.cpp)
target_include_directories(phenorig_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phenorig_util PUBLIC tl::expected PRIVATE tomlplusplus::tomlplusplus)

add_library(phenorig_plc STATIC plc/endpoint.cpp plc/register_profile.cpp plc/turntable_client.cpp)
target_link_libraries(phenorig_plc PUBLIC phenorig_util phenorig_common PkgConfig::MODBUS)

add_library(phenorig_rig STATIC rig/rig_file.cpp)
target_link_libraries(phenorig_rig PUBLIC phenorig_plc phenorig_util)

add_executable(phenorig app/phenorig_main.cpp app/turntable_command.cpp)
target_link_libraries(phenorig PRIVATE phenorig_rig phenorig_plc CLI11::CLI11 nlohmann_json::nlohmann_json)

# The trait engine: depends on no rig code (a user can take it alone).
add_library(phenorig_traits STATIC traits/cloud.cpp traits/io/cloud_io.cpp traits/io/ply_header.cpp traits/io/text_cloud.cpp
  traits/measure/canopy_1d.cpp traits/measure/voxel_traits.cpp)
target_include_directories(phenorig_traits PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PCL_INCLUDE_DIRS})
target_link_libraries(phenorig_traits PUBLIC phenorig_util Eigen3::Eigen PRIVATE ${PCL_LIBRARIES})
