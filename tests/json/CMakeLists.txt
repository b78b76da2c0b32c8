# Tests of json/: atomic file writing and the viewer page (scene contents; the page in headless
# Chromium, its PNG decoded by the test itself).
trigrasp_test(json_output_test SOURCES output_test.cc DEPS trigrasp::json)
trigrasp_test(json_viewer_page_test SOURCES viewer_page_test.cc DEPS trigrasp::json)
add_test(NAME json_viewer_page_browser
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/viewer_page_browser_test.py)
set_tests_properties(json_viewer_page_browser PROPERTIES TIMEOUT 600
  ENVIRONMENT "TRIGRASP_BIN=$<TARGET_FILE:trigrasp>;TRIGRASP_SOURCE_DIR=${TRIGRASP_SOURCE_ROOT}")
