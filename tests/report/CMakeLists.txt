# the campaign report (cablesim report) opened in headless Chromium
add_test(NAME report_in_browser COMMAND ${CABLESIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.py
         $<TARGET_FILE:cablesim> ${CMAKE_CURRENT_SOURCE_DIR}/tiny.yaml ${CMAKE_CURRENT_BINARY_DIR}/report_in_browser)
set_tests_properties(report_in_browser PROPERTIES PASS_REGULAR_EXPRESSION "report checked in the browser"
                     FAIL_REGULAR_EXPRESSION "FAIL: " LABELS report TIMEOUT 300)
