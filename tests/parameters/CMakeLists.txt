# The parameter table (tonemap/parameters.hpp) and every front end that reads it: the
# grammar, the shim's settings (linked from interpose's hdrshim_settings), the tm* setters,
# the launcher's and hdrtm's options, and the docs' tables.
add_executable(parameter_tests
  parameters_test.cpp
  settings_test.cpp
  config_files_test.cpp
  tm_setters_test.cpp
  front_ends_test.cpp
  docs_test.cpp)
target_link_libraries(parameter_tests PRIVATE hdrshim_settings tonemap test_support
                                              GTest::gtest_main)
add_dependencies(parameter_tests hdrtm hdrshim_launcher hdrshim hdrshim_impl)
target_compile_definitions(parameter_tests PRIVATE
  ${HDRSHIM_TEST_DEFINITIONS}
  LAUNCHER_PATH="$<TARGET_FILE:hdrshim_launcher>"
  DOCS_DIR="${PROJECT_SOURCE_DIR}/docs"
  TM_HEADER="${PROJECT_SOURCE_DIR}/tonemap/include/tonemap/tm.h")
gtest_discover_tests(parameter_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
