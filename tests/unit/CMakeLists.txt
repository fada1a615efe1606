add_executable(unit_tests
  motion_test.cpp trigger_plan_test.cpp controller_test.cpp modbus_slave_test.cpp rtu_framer_test.cpp
  endpoint_test.cpp register_profile_test.cpp rig_file_test.cpp cloud_io_test.cpp canopy_1d_test.cpp voxel_traits_test.cpp
  daemon_pieces_test.cpp canopy_parameters_test.cpp degenerate_clouds_test.cpp hostile_clouds_test.cpp fuzz_regressions_test.cpp silhouette_test.cpp filters_test.cpp preprocess_test.cpp platform_traits_test.cpp plant_synth_test.cpp
  frame_pairing_test.cpp camera_geometry_test.cpp carving_test.cpp surface_refine_test.cpp recon_input_test.cpp colmap_dense_test.cpp camera_drivers_test.cpp database_test.cpp schedule_test.cpp scan_writer_test.cpp
  barcode_decoder_test.cpp organs_test.cpp labelled_truth_test.cpp analysis_test.cpp growth_test.cpp thermal_time_test.cpp linux_climate_test.cpp repeatability_test.cpp las_test.cpp roughness_test.cpp cloth_ground_test.cpp trait_uncertainty_test.cpp ds18b20_test.cpp regularise_test.cpp plot_traits_test.cpp instance_evaluation_test.cpp plant_instances_test.cpp
  organ_bootstrap_test.cpp poisson_leaf_mesh_test.cpp ${CMAKE_SOURCE_DIR}/host/app/organ_bootstrap.cpp)
target_link_libraries(unit_tests PRIVATE fw_core fw_linux_climate phenorig_rig phenorig_traits phenorig_analysis phenorig_synth phenorig_acquire phenorig_recon phenorig_render phenorig_camera phenorig_store phenorig_daemon SQLite::SQLite3 opencv_imgcodecs ${PCL_LIBRARIES} GTest::gtest_main)
target_include_directories(unit_tests PRIVATE ${PCL_INCLUDE_DIRS} ${CMAKE_SOURCE_DIR}/tests/fuzz ${CMAKE_SOURCE_DIR}/tests/support)
# Tests build records from their first few fields ({"P1", "", "W82"}): the rest's defaults are meant.
target_compile_options(unit_tests PRIVATE -Wno-missing-field-initializers)
target_compile_definitions(unit_tests PRIVATE PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(unit_tests TEST_PREFIX "unit." DISCOVERY_TIMEOUT 30)
