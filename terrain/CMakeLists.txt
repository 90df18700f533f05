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

# libterrain_render: the renderer (selection, geomorphs, stitching, drawing), shaders/terrain.
find_package(glm REQUIRED CONFIG)
file(GLOB TERRAIN_SHADER_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/shaders/terrain/*.vert"
     "${PROJECT_SOURCE_DIR}/shaders/terrain/*.frag" "${PROJECT_SOURCE_DIR}/shaders/terrain/*.glsl")
embed_shaders("${CMAKE_CURRENT_BINARY_DIR}/terrain_shader_sources.cpp" NAMESPACE terrain::render
              ${TERRAIN_SHADER_FILES})
add_library(terrain_render STATIC
  render/camera.cpp
  render/camera_path.cpp
  render/mesh_set.cpp
  render/geomorph.cpp
  render/selection.cpp
  render/stitching.cpp
  render/surface_error.cpp
  render/tile_store.cpp
  render/renderer.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/terrain_shader_sources.cpp
)
target_include_directories(terrain_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(terrain_render PUBLIC terrain glad_mx glm::glm)
