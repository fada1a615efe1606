# The dashboard in Debian's Chromium (Playwright), against phenorigd and rig-sim as processes.
# browser-seed writes the short season the charts are checked on. rig-sim's camera takes the
# loopback's GVCP port, so the test holds that lock; its cost makes ctest start it first, beside
# the tests that need no camera, rather than last, after every other camera test.
add_executable(browser-seed seed_season.cpp)
target_link_libraries(browser-seed PRIVATE phenorig_store SQLiteCpp)
add_test(NAME browser.dashboard COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
set_tests_properties(browser.dashboard PROPERTIES TIMEOUT 900 RESOURCE_LOCK gige_loopback COST 1000
  ENVIRONMENT "PHENORIG_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PHENORIG_SOURCE_DIR=${CMAKE_SOURCE_DIR};PHENORIG_WEB_DIR=${CMAKE_BINARY_DIR}/web;PHENORIG_BROWSER_OUT=${CMAKE_BINARY_DIR}/browser-results")
