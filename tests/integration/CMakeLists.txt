# A test binary that runs the project's programs as processes: the tests' helpers, where the
# programs are, and ctest's limits. LOCK names the resource it must have to itself (the
# loopback's GVCP port, the test Slurm cluster's ports); one, as gtest_discover_tests passes
# no list through.
function(phenorig_process_test name source)
  cmake_parse_arguments(T "" "TIMEOUT;LOCK" "LIBS;NEEDS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE PHENORIG_BIN_DIR="${CMAKE_BINARY_DIR}/bin" PHENORIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${name} ${T_NEEDS})
  set(properties TIMEOUT ${T_TIMEOUT})
  if(T_LOCK)
    list(APPEND properties RESOURCE_LOCK ${T_LOCK})
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "integration." DISCOVERY_TIMEOUT 30 PROPERTIES ${properties})
endfunction()

# The host's client against the firmware's sim port over loopback Modbus TCP and an RTU pty pair.
add_executable(integration_tests turntable_link_test.cpp link_fault_test.cpp turntable_cli_test.cpp
  modbus_wire_test.cpp traits_cli_test.cpp organs_cli_test.cpp model_cli_test.cpp field_cli_test.cpp plots_cli_test.cpp
  plants_in_plot_cli_test.cpp)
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
phenorig_process_test(daemon_tests daemon_test.cpp
  LIBS SQLite::SQLite3 PkgConfig::HTTPLIB nlohmann_json::nlohmann_json opencv_imgcodecs
  NEEDS phenorigd phenorig rig-sim
  TIMEOUT 300
  LOCK gige_loopback)

# What phenorigd serves the dashboard: the rig's hardware, plant edits, the dashboard's files.
phenorig_process_test(daemon_dashboard_tests daemon_dashboard_test.cpp
  LIBS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  NEEDS phenorigd phenorig rig-sim
  TIMEOUT 180
  LOCK gige_loopback)

# The API load test: a scan under 200+ requests a second keeps every frame.
phenorig_process_test(daemon_load_tests daemon_load_test.cpp
  LIBS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  NEEDS phenorigd phenorig rig-sim
  TIMEOUT 300
  LOCK gige_loopback)

# phenorig calibrate on a board that rig-sim shows; rig-sim's camera takes the GVCP port.
phenorig_process_test(calibration_tests calibrate_cli_test.cpp
  LIBS phenorig_rig
  NEEDS phenorig rig-sim
  TIMEOUT 300
  LOCK gige_loopback)

# phenorigd against hostile clients (slow headers, thousands of connections, oversized bodies):
# no rig needed, so beside the other tests.
phenorig_process_test(daemon_hostile_tests daemon_hostile_test.cpp
  LIBS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  NEEDS phenorigd
  TIMEOUT 300)

# Growth curves and the climate log from phenorigd's stored season, with turntable-sim's air
# sensor (no camera), so beside the other tests.
phenorig_process_test(daemon_growth_tests daemon_growth_test.cpp
  LIBS phenorig_store SQLiteCpp PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  NEEDS phenorigd phenorig turntable-sim
  TIMEOUT 120)

# A simulated season: rig-sim's plant grows in the thermal time of its controller's air, on a
# clock it shares with phenorigd, which scans it weekly; some 8 minutes. rig-sim's camera takes
# the GVCP port.
phenorig_process_test(daemon_season_tests daemon_season_test.cpp
  LIBS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json phenorig_sched
  NEEDS phenorigd phenorig rig-sim
  TIMEOUT 900
  LOCK gige_loopback)

# phenorigd's jobs as processes (SIGTERM, kill -9, restarts); rig-sim's camera takes the GVCP port.
phenorig_process_test(daemon_jobs_tests daemon_jobs_test.cpp
  LIBS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  NEEDS phenorigd phenorig rig-sim
  TIMEOUT 300
  LOCK gige_loopback)

# phenorigd with its jobs on a test Slurm cluster of its own (its own ports, so beside the
# runner's): retries, re-attaching, stored once. Its time-limit case waits the controller's
# 60-90 s twice, so it may take some 5 minutes.
phenorig_process_test(daemon_slurm_tests daemon_slurm_test.cpp
  LIBS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  NEEDS phenorigd phenorig rig-sim
  TIMEOUT 900
  LOCK gige_loopback)

# The job runner's contract on the local backend and on a real single-node Slurm cluster that
# the tests start (tests/support/slurm_cluster.sh); the cluster's ports are the lock.
phenorig_process_test(job_runner_tests job_runner_test.cpp
  LIBS phenorig_jobs PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  NEEDS phenorig
  TIMEOUT 300
  LOCK slurm_cluster)
