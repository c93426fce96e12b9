# The report tests build the bundled example with the pipeline library, decode PNGs with cairo and
# read the JSON files the page names; the browser test runs /usr/bin/chromium when installed.
file(GLOB report_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tipforge_add_test(report_test SOURCES ${report_tests}
                  DEPS tipforge::report tipforge::pipeline tipforge::io nlohmann_json::nlohmann_json PkgConfig::CAIRO)
