add_executable(hdrtm
  main.cpp
  map_command.cpp
  compare_command.cpp
  stats_command.cpp
  convert_command.cpp
  accuracy_command.cpp
  bench_command.cpp
  report_command.cpp
  report_operators.cpp
  parameters_command.cpp
  timing.cpp
  output.cpp
  frame_pattern.cpp
  operator_options.cpp
  operators_command.cpp
  look_command.cpp
)
target_link_libraries(hdrtm PRIVATE tonemap CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(hdrtm PRIVATE HDRSHIM_VERSION="${PROJECT_VERSION}")
