# The host's client against the firmware's sim port over loopback Modbus TCP and an RTU pty pair.
add_executable(integration_tests turntable_link_test.cpp link_fault_test.cpp turntable_cli_test.cpp
  modbus_wire_test.cpp traits_cli_test.cpp)
target_link_libraries(integration_tests PRIVATE phenorig_plc phenorig_traits nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(integration_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(integration_tests PRIVATE PHENORIG_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                     PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(integration_tests turntable-sim phenorig plant-synth)
gtest_discover_tests(integration_tests TEST_PREFIX "integration." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 120)
add_test(NAME integration.linux_port_without_gpio
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/linux_port_no_gpio_test.sh $<TARGET_FILE:turntable-linux>)

# Camera tests: each starts a simulated GigE camera on the loopback's GVCP port, so they run one
# at a time (RESOURCE_LOCK), never beside another test that does the same.
add_executable(camera_tests aravis_camera_test.cpp rig_sim_test.cpp scan_acquisition_test.cpp)
target_link_libraries(camera_tests PRIVATE phenorig_camera phenorig_rigsim phenorig_plc phenorig_acquire GTest::gtest_main)
target_compile_definitions(camera_tests PRIVATE PHENORIG_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(camera_tests phenorig)
gtest_discover_tests(camera_tests TEST_PREFIX "integration." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 120 RESOURCE_LOCK gige_loopback)

# phenorigd and rig-sim as processes; rig-sim's camera takes the loopback's GVCP port.
add_executable(daemon_tests daemon_test.cpp)
target_link_libraries(daemon_tests PRIVATE SQLite::SQLite3 PkgConfig::HTTPLIB nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(daemon_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(daemon_tests PRIVATE PHENORIG_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(daemon_tests phenorigd phenorig rig-sim)
gtest_discover_tests(daemon_tests TEST_PREFIX "integration." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 300 RESOURCE_LOCK gige_loopback)

# The API load test: a scan under 200+ requests a second keeps every frame.
add_executable(daemon_load_tests daemon_load_test.cpp)
target_link_libraries(daemon_load_tests PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(daemon_load_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(daemon_load_tests PRIVATE PHENORIG_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                     PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(daemon_load_tests phenorigd phenorig rig-sim)
gtest_discover_tests(daemon_load_tests TEST_PREFIX "integration." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 300 RESOURCE_LOCK gige_loopback)

# phenorig calibrate on a board that rig-sim shows; rig-sim's camera takes the GVCP port.
add_executable(calibration_tests calibrate_cli_test.cpp)
target_link_libraries(calibration_tests PRIVATE phenorig_rig GTest::gtest_main)
target_include_directories(calibration_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(calibration_tests PRIVATE PHENORIG_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                     PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(calibration_tests phenorig rig-sim)
gtest_discover_tests(calibration_tests TEST_PREFIX "integration." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 300 RESOURCE_LOCK gige_loopback)

# phenorigd against hostile clients (slow headers, thousands of connections, oversized bodies):
# no rig needed, so beside the other tests.
add_executable(daemon_hostile_tests daemon_hostile_test.cpp)
target_link_libraries(daemon_hostile_tests PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(daemon_hostile_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(daemon_hostile_tests PRIVATE PHENORIG_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                        PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(daemon_hostile_tests phenorigd)
gtest_discover_tests(daemon_hostile_tests TEST_PREFIX "integration." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# phenorigd's jobs as processes (SIGTERM, kill -9, restarts); rig-sim's camera takes the GVCP port.
add_executable(daemon_jobs_tests daemon_jobs_test.cpp)
target_link_libraries(daemon_jobs_tests PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(daemon_jobs_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(daemon_jobs_tests PRIVATE PHENORIG_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                     PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(daemon_jobs_tests phenorigd phenorig rig-sim)
gtest_discover_tests(daemon_jobs_tests TEST_PREFIX "integration." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 300 RESOURCE_LOCK gige_loopback)

# The job runner's contract on the local backend and on a real single-node Slurm cluster that
# the tests start (tests/support/slurm_cluster.sh); the cluster's ports are the lock.
add_executable(job_runner_tests job_runner_test.cpp)
target_link_libraries(job_runner_tests PRIVATE phenorig_jobs PkgConfig::HTTPLIB nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(job_runner_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(job_runner_tests PRIVATE PHENORIG_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                    PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(job_runner_tests phenorig)
gtest_discover_tests(job_runner_tests TEST_PREFIX "integration." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 300 RESOURCE_LOCK slurm_cluster)
