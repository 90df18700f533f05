# libterrain: the terrain pre-processor (Schneider & Westermann 2006): DEM input, tiles, the
# nested L-infinity mesh hierarchy, packed progressive vertex data and the .hdrt file format.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GDAL REQUIRED IMPORTED_TARGET GLOBAL gdal)
# Debian's libsquish.pc names an include directory of /include, which CMake refuses: found by hand.
find_path(SQUISH_INCLUDE_DIR squish.h REQUIRED)
find_library(SQUISH_LIBRARY squish REQUIRED)

add_library(terrain STATIC
  build/mapped_file.cpp
  build/dem_pgm.cpp
  build/dem_raw.cpp
  build/dem_gdal.cpp
  build/dem_generate.cpp
  build/dem_common.cpp
  build/tiler.cpp
  build/quadtree_mesh.cpp
  build/fan_order.cpp
  build/vertex_packing.cpp
  build/texture.cpp
  build/tile_format.cpp
  build/build.cpp
)
target_include_directories(terrain PUBLIC include PRIVATE build ${SQUISH_INCLUDE_DIR})
target_link_libraries(terrain PRIVATE PkgConfig::GDAL ${SQUISH_LIBRARY} PkgConfig::DEFLATE Threads::Threads)

# shaders/terrain/, embedded as terrain::shader_source (terrain/shader_program.hpp), apart from
# libtonemap's shaders/; the renderer and the sky both read it.
file(GLOB TERRAIN_SHADER_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/shaders/terrain/*.vert"
     "${PROJECT_SOURCE_DIR}/shaders/terrain/*.frag" "${PROJECT_SOURCE_DIR}/shaders/terrain/*.glsl")
embed_shaders("${CMAKE_CURRENT_BINARY_DIR}/terrain_shader_sources.cpp" NAMESPACE terrain
              ${TERRAIN_SHADER_FILES})
add_library(terrain_shaders STATIC
  render/shader_program.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/terrain_shader_sources.cpp
)
target_include_directories(terrain_shaders PUBLIC include)
target_link_libraries(terrain_shaders PRIVATE glad_mx)

# The renderer's light (render/sky*.cpp, shaders/terrain/sky.*; docs/terrain_runtime.md):
# the double-precision Preetham sky and sun, and its GPU twin.
add_library(terrain_sky STATIC
  render/sky.cpp
  render/sky_gl.cpp
)
target_include_directories(terrain_sky PUBLIC include)
target_link_libraries(terrain_sky PUBLIC terrain_shaders PRIVATE glad_mx)

# The renderer's memory manager (render/: chunk_pool, pager, gl_tile_pool; docs/terrain_runtime.md
# "Memory manager"): the pool's bookkeeping and the paging thread are GL-free, the GL layer is
# one file on the caller's glad context.
find_package(Threads REQUIRED)
add_library(terrain_paging STATIC
  render/chunk_pool.cpp
  render/pager.cpp
  render/gl_tile_pool.cpp
)
target_include_directories(terrain_paging PUBLIC include)
target_link_libraries(terrain_paging PUBLIC terrain Threads::Threads PRIVATE glad_mx)

# libterrain_render: the renderer (selection, geomorphs, stitching, drawing), shaders/terrain.
find_package(glm REQUIRED CONFIG)
add_library(terrain_render STATIC
  render/camera.cpp
  render/camera_path.cpp
  render/flight.cpp
  render/mesh_set.cpp
  render/geomorph.cpp
  render/selection.cpp
  render/stitching.cpp
  render/surface_error.cpp
  render/tile_store.cpp
  render/paged_tile_store.cpp
  render/renderer.cpp
  render/normal_map.cpp
  render/offscreen_target.cpp
)
target_include_directories(terrain_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(terrain_render PUBLIC terrain terrain_paging terrain_shaders terrain_sky glad_mx
                      glm::glm)
