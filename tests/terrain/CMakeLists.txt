# The terrain pre-processor's tests: G1 and G2 of terrain-anchors.md §9, input, format, command.
add_executable(terrain_tests
  terrain_test_support.cpp
  mesh_hierarchy_test.cpp
  dem_input_test.cpp
  tile_format_test.cpp
  hdrterrain_cli_test.cpp
  texture_test.cpp
)
target_link_libraries(terrain_tests PRIVATE terrain PkgConfig::GDAL PkgConfig::STB ${SQUISH_LIBRARY} GTest::gtest_main)
target_include_directories(terrain_tests PRIVATE ${SQUISH_INCLUDE_DIR})
target_compile_definitions(terrain_tests PRIVATE
  TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  HDRTERRAIN_PATH="$<TARGET_FILE:hdrterrain>")
add_dependencies(terrain_tests hdrterrain)
gtest_discover_tests(terrain_tests TEST_PREFIX "terrain." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The renderer's gates (G3–G6) on the CPU, and its command on llvmpipe.
add_executable(terrain_render_tests
  terrain_test_support.cpp
  render_gates_test.cpp
  render_command_test.cpp
  flight_test.cpp
  sky_lighting_test.cpp
  egl_test_context.cpp
)
target_link_libraries(terrain_render_tests PRIVATE terrain_render terrain tonemap_files
                      OpenGL::EGL PkgConfig::STB nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(terrain_render_tests PRIVATE
  TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  HDRTERRAIN_PATH="$<TARGET_FILE:hdrterrain>")
add_dependencies(terrain_render_tests hdrterrain)
gtest_discover_tests(terrain_render_tests TEST_PREFIX "terrain." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600)

# The renderer's memory manager (G7): the pool, the pager, its GL layer.
add_executable(terrain_paging_tests
  paging_test_support.cpp
  chunk_pool_test.cpp
  pager_test.cpp
  gl_tile_pool_test.cpp
  egl_test_context.cpp
)
target_link_libraries(terrain_paging_tests PRIVATE terrain_paging glad_mx OpenGL::EGL GTest::gtest_main)
gtest_discover_tests(terrain_paging_tests TEST_PREFIX "terrain." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The renderer on the memory manager (G7 in the renderer): PagedTileStore on EGL (llvmpipe).
add_executable(terrain_paged_store_tests paged_store_test.cpp egl_test_context.cpp)
target_link_libraries(terrain_paged_store_tests PRIVATE terrain_render OpenGL::EGL GTest::gtest_main)
gtest_discover_tests(terrain_paged_store_tests TEST_PREFIX "terrain." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600)

# The renderer's sky and sun: the reference against Preetham's formulas, the GLSL against it.
add_executable(terrain_sky_tests sky_test.cpp sky_gl_test.cpp egl_test_context.cpp)
target_link_libraries(terrain_sky_tests PRIVATE terrain_sky glad_mx OpenGL::EGL GTest::gtest_main)
gtest_discover_tests(terrain_sky_tests TEST_PREFIX "terrain." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The renderer under the shim (OSMesa, headless): the sunward flight's adaptation.
add_executable(terrain_shim_tests terrain_test_support.cpp shim_flight_test.cpp)
target_link_libraries(terrain_shim_tests PRIVATE terrain terrain_sky tonemap_files tonemap_reference
                      PkgConfig::STB
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(terrain_shim_tests PRIVATE
  TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  HDRTERRAIN_PATH="$<TARGET_FILE:hdrterrain>"
  LAUNCHER_PATH="$<TARGET_FILE:hdrshim_launcher>")
add_dependencies(terrain_shim_tests hdrterrain hdrshim hdrshim_impl hdrshim_launcher)
gtest_discover_tests(terrain_shim_tests TEST_PREFIX "terrain." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600)
