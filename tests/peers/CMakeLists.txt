# Peers: Modbus masters nobody here wrote, talking to turntable-sim. The install script installs
# every peer, so a missing one fails (it never skips).
add_test(NAME peers.mbpoll COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mbpoll_test.sh $<TARGET_FILE:turntable-sim>)
add_test(NAME peers.pymodbus COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/pymodbus_test.py $<TARGET_FILE:turntable-sim>)
set_tests_properties(peers.mbpoll peers.pymodbus PROPERTIES TIMEOUT 60)

# statsmodels refits what `phenorig model` fits.
add_test(NAME peers.statsmodels COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/statsmodels_test.py $<TARGET_FILE:phenorig>)
set_tests_properties(peers.statsmodels PROPERTIES TIMEOUT 120)

# Open3D reads the clouds the trait engine writes and checks its filters; R's dbscan package checks its HDBSCAN.
add_executable(peer_tests open3d_ply_test.cpp open3d_filters_test.cpp hdbscan_r_test.cpp)
target_link_libraries(peer_tests PRIVATE phenorig_traits GTest::gtest_main)
target_include_directories(peer_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
gtest_discover_tests(peer_tests TEST_PREFIX "peers." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# arv-tool against rig-sim's camera, from another process; one GigE test at a time on loopback.
add_test(NAME peers.arv_tool COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/arv_tool_test.sh $<TARGET_FILE:rig-sim>
         ${CMAKE_SOURCE_DIR}/rigs/sim-camera.xml)
set_tests_properties(peers.arv_tool PROPERTIES TIMEOUT 120 RESOURCE_LOCK gige_loopback)

# CloudCompare's ROUGH tool (headless) against `phenorig roughness` on the same clouds.
add_test(NAME peers.cloudcompare_roughness COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cloudcompare_roughness_test.py
         $<TARGET_FILE:phenorig>)
set_tests_properties(peers.cloudcompare_roughness PROPERTIES TIMEOUT 120)

# copc (npm: an independent LAS reader) reads the LAS files phenorig writes.
add_test(NAME peers.las_copc COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/las_copc_test.sh $<TARGET_FILE:plant-synth> ${CMAKE_SOURCE_DIR})
set_tests_properties(peers.las_copc PROPERTIES TIMEOUT 180)
