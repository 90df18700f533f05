# libtonemap: the double-precision reference (reference/) and image I/O (io/).
add_library(tonemap
  reference/params.cpp
  reference/luminance.cpp
  reference/log_average.cpp
  reference/global_operator.cpp
  reference/gaussian.cpp
  reference/local_operator.cpp
  reference/settled_blocks.cpp
  reference/color_recovery.cpp
  reference/adaptation.cpp
  reference/encode.cpp
  reference/metrics.cpp
  reference/statistics.cpp
  reference/pipeline.cpp
  io/error.cpp
  io/atomic_file.cpp
  io/exr.cpp
  io/byte_reader.cpp
  io/radiance_hdr.cpp
  io/radiance_hdr_write.cpp
  io/pfm.cpp
  io/png.cpp
  io/tiff.cpp
  io/stb_codec.cpp
  io/image_file.cpp
  gpu/headless_context.cpp
  gpu/program.cpp
  gpu/gl_loader.cpp
  gpu/pipeline.cpp
  gpu/compute_pass.cpp
  gpu/accuracy.cpp
  gpu/state_guard.cpp
  gpu/tm.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp
)
file(GLOB SHADER_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/shaders/*.vert" "${PROJECT_SOURCE_DIR}/shaders/*.frag"
     "${PROJECT_SOURCE_DIR}/shaders/*.comp"
     "${PROJECT_SOURCE_DIR}/shaders/*.glsl")
embed_shaders("${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp" ${SHADER_FILES})
target_include_directories(tonemap PUBLIC include PRIVATE .)
target_link_libraries(tonemap PRIVATE OpenEXR::OpenEXR PkgConfig::STB TIFF::TIFF glad_mx OpenGL::EGL PkgConfig::OSMESA)
