add_executable(gen-registers-md gen-registers-md/gen_registers_md.cpp)
target_link_libraries(gen-registers-md PRIVATE phenorig_common)
# common/REGISTERS.md is regenerated whenever the register table changes.
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/registers_md.stamp
  COMMAND gen-registers-md ${CMAKE_SOURCE_DIR}/common/REGISTERS.md
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/registers_md.stamp
  DEPENDS gen-registers-md ${CMAKE_SOURCE_DIR}/common/register_map.def
  COMMENT "Generating common/REGISTERS.md")
add_custom_target(registers_md ALL DEPENDS ${CMAKE_BINARY_DIR}/registers_md.stamp)

# plant-synth: synthetic plants with ground truth (a library, for rig-sim and the tests too).
add_library(phenorig_synth STATIC plant-synth/mesh.cpp plant-synth/shapes.cpp plant-synth/plant.cpp
  plant-synth/sample.cpp plant-synth/ground_truth.cpp plant-synth/mesh_distance.cpp plant-synth/field.cpp)
target_include_directories(phenorig_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phenorig_synth PUBLIC phenorig_traits nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL)
add_executable(plant-synth plant-synth/plant_synth_main.cpp plant-synth/field_command.cpp)
target_link_libraries(plant-synth PRIVATE phenorig_synth CLI11::CLI11)

# rig-sim: the simulated rig (turntable firmware + GigE camera + trigger line) in one process.
add_library(phenorig_rigsim STATIC rig-sim/rig_sim.cpp)
target_include_directories(phenorig_rigsim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phenorig_rigsim PUBLIC fw_sim phenorig_camera)
# The scene renderer: Embree ray casting of plant-synth scenes through the rig's camera.
add_library(phenorig_render STATIC rig-sim/render/scene_renderer.cpp rig-sim/plant_scene.cpp rig-sim/view_set.cpp
  rig-sim/board_scene.cpp rig-sim/growing_scene.cpp)
target_include_directories(phenorig_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phenorig_render PUBLIC phenorig_synth phenorig_rig phenorig_camera fw_sim embree PRIVATE opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
add_executable(rig-sim rig-sim/rig_sim_main.cpp)
target_link_libraries(rig-sim PRIVATE phenorig_rigsim phenorig_render phenorig_rig CLI11::CLI11)

# Benchmarks (not tests): tools/bench/README.md.
add_executable(bench_camera bench/bench_camera.cpp)
target_link_libraries(bench_camera PRIVATE phenorig_camera phenorig_render phenorig_synth PkgConfig::ARAVIS)
add_executable(bench_organs bench/bench_organs.cpp)
# PCL's region growing, the peer: its segmentation and features libraries, by name (the build
# needs no other part of them).
target_link_libraries(bench_organs PRIVATE phenorig_traits ${PCL_LIBRARIES} pcl_segmentation pcl_features pcl_search pcl_kdtree)
target_include_directories(bench_organs PRIVATE ${PCL_INCLUDE_DIRS})
# PCL's progressive morphological filter, the ground peer (pcl_segmentation and what it calls).
add_executable(bench_ground bench/bench_ground.cpp)
target_link_libraries(bench_ground PRIVATE phenorig_traits ${PCL_LIBRARIES} pcl_segmentation pcl_filters pcl_search pcl_kdtree)
target_include_directories(bench_ground PRIVATE ${PCL_INCLUDE_DIRS})
# Leaves meshed by Poisson reconstruction (the peer, Open3D's, runs in bench_leaf_mesh.sh).
add_executable(bench_leaf_mesh bench/bench_leaf_mesh.cpp)
target_link_libraries(bench_leaf_mesh PRIVATE phenorig_traits nlohmann_json::nlohmann_json)
# Plant instances in a plot against PCL's Euclidean clustering (pcl_segmentation).
add_executable(bench_instances bench/bench_instances.cpp)
target_link_libraries(bench_instances PRIVATE phenorig_traits phenorig_synth ${PCL_LIBRARIES} pcl_segmentation pcl_search pcl_kdtree)
target_include_directories(bench_instances PRIVATE ${PCL_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR})
