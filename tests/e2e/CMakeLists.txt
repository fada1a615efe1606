# End to end on the simulated rig: scan, reconstruct, measure, against the plant's ground truth.
# It starts a simulated GigE camera on the loopback's GVCP port, so it shares the camera tests' lock.
add_executable(e2e_tests scan_to_traits_test.cpp)
target_link_libraries(e2e_tests PRIVATE phenorig_acquire phenorig_recon phenorig_rigsim phenorig_render phenorig_synth
  GTest::gtest_main)
target_compile_definitions(e2e_tests PRIVATE PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(e2e_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 600 RESOURCE_LOCK gige_loopback)

# Photographs without a turntable record (structure from motion); no camera, so no lock.
add_executable(photo_e2e_tests photos_to_traits_test.cpp)
target_link_libraries(photo_e2e_tests PRIVATE phenorig_recon phenorig_render phenorig_synth GTest::gtest_main)
target_compile_definitions(photo_e2e_tests PRIVATE PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(photo_e2e_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 600)
