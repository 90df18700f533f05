# libtonemap in five static libraries, so that each user links what it needs:
#   tonemap_reference  the double-precision stages and their parameters (no dependency)
#   tonemap_io         the formats the library reads and writes itself (OpenEXR, stb, libdeflate)
#   tonemap_files      any image file by its content: tonemap_io plus TIFF (libtiff)
#   tonemap_gpu        the GPU pipeline and the tm* C API (glad, EGL; OSMesa when asked for)
#   tonemap_cpu        the fast CPU path: every stage in float, on every core
# `tonemap` is all five. The shim links tonemap_gpu and tonemap_io alone (captures are EXR and
# PNG): no libtiff in a game's process, and less to install for the 32-bit build.
add_library(tonemap_reference STATIC
  reference/params.cpp
  reference/parameters.cpp
  reference/text_values.cpp
  reference/frame_set.cpp
  reference/luminance.cpp
  reference/gamma_ramp.cpp
  reference/log_average.cpp
  reference/global_operator.cpp
  reference/gaussian.cpp
  reference/local_operator.cpp
  reference/settled_blocks.cpp
  reference/color_recovery.cpp
  reference/gamut.cpp
  reference/expand.cpp
  reference/adaptation.cpp
  reference/encode.cpp
  reference/metrics.cpp
  reference/statistics.cpp
  reference/pipeline.cpp
  reference/sampling.cpp
  reference/curve.cpp
  reference/operator_frame.cpp
  reference/operators/registry.cpp
  reference/operators/reinhard02.cpp
  reference/operators/drago03.cpp
  reference/operators/reinhard05.cpp
  reference/operators/ward97.cpp
  reference/operators/tumblin99.cpp
  reference/operators/pattanaik00.cpp
)
target_include_directories(tonemap_reference PUBLIC include PRIVATE .)

add_library(tonemap_io STATIC
  io/error.cpp
  io/atomic_file.cpp
  io/exr.cpp
  io/byte_reader.cpp
  io/radiance_hdr.cpp
  io/radiance_hdr_write.cpp
  io/pfm.cpp
  io/png.cpp
  io/stb_codec.cpp
)
target_include_directories(tonemap_io PUBLIC include PRIVATE .)
target_link_libraries(tonemap_io PUBLIC tonemap_reference PRIVATE OpenEXR::OpenEXR PkgConfig::STB
                                                                PkgConfig::DEFLATE)

add_library(tonemap_gpu STATIC
  gpu/headless_context.cpp
  gpu/program.cpp
  gpu/gl_loader.cpp
  gpu/targets.cpp
  gpu/stage_timer.cpp
  gpu/passes.cpp
  gpu/log_average.cpp
  gpu/adaptation.cpp
  gpu/gaussian.cpp
  gpu/gaussian_packed.cpp
  gpu/settled_blocks.cpp
  gpu/local_operator.cpp
  gpu/display.cpp
  gpu/gamma_ramp.cpp
  gpu/sampled_operator.cpp
  gpu/sorted_samples.cpp
  gpu/statistics_readback.cpp
  gpu/pipeline.cpp
  gpu/compute_pass.cpp
  gpu/accuracy.cpp
  gpu/state_guard.cpp
  gpu/tm.cpp
  gpu/frame_bench.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp
)
file(GLOB SHADER_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/shaders/*.vert" "${PROJECT_SOURCE_DIR}/shaders/*.frag"
     "${PROJECT_SOURCE_DIR}/shaders/*.comp"
     "${PROJECT_SOURCE_DIR}/shaders/*.glsl")
embed_shaders("${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp" ${SHADER_FILES})
target_include_directories(tonemap_gpu PUBLIC include PRIVATE .)
# OSMesa's headers only: the library is opened when an OSMesa context is asked for
# (headless_context.cpp), so that programs that never ask do not load LLVM.
target_include_directories(tonemap_gpu PRIVATE ${OSMESA_INCLUDE_DIRS})
target_link_libraries(tonemap_gpu PUBLIC tonemap_reference PRIVATE glad_mx OpenGL::EGL ${CMAKE_DL_LIBS})

if(HDRSHIM_SHIM_ONLY)
  return()
endif()

add_library(tonemap_files STATIC
  io/tiff.cpp
  io/image_file.cpp
)
target_include_directories(tonemap_files PUBLIC include PRIVATE .)
target_link_libraries(tonemap_files PUBLIC tonemap_io PRIVATE TIFF::TIFF)

# The fast path's loops vectorise at -O3 once comparisons may be if-converted
# (-fno-trapping-math: nothing reads the FP exception flags).
find_package(Threads REQUIRED)
add_library(tonemap_cpu STATIC
  cpu/options.cpp
  cpu/parallel.cpp
  cpu/float_plane.cpp
  cpu/luminance.cpp
  cpu/log_average.cpp
  cpu/global_operator.cpp
  cpu/gaussian.cpp
  cpu/settled_blocks.cpp
  cpu/local_operator.cpp
  cpu/color_recovery.cpp
  cpu/gamut.cpp
  cpu/encode.cpp
  cpu/pipeline.cpp
)
target_include_directories(tonemap_cpu PUBLIC include PRIVATE .)
target_link_libraries(tonemap_cpu PUBLIC tonemap_reference PRIVATE Threads::Threads)
target_compile_options(tonemap_cpu PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3> -fno-trapping-math
                                           -fno-math-errno)

add_library(tonemap INTERFACE)
target_link_libraries(tonemap INTERFACE tonemap_reference tonemap_io tonemap_files tonemap_gpu
                                        tonemap_cpu)
