# Generates a multi-context glad loader (GL 4.5 core + GLES 3.2, merged) at build time with
# Debian's python3-glad, from the specification files it ships (--reproducible: no download).
find_program(GLAD_EXECUTABLE glad REQUIRED)
set(GLAD_OUT "${CMAKE_BINARY_DIR}/generated/glad")
add_custom_command(
  OUTPUT "${GLAD_OUT}/src/gl.c" "${GLAD_OUT}/include/glad/gl.h"
  COMMAND "${GLAD_EXECUTABLE}" --quiet --reproducible --api "gl:core=4.5,gles2=3.2" --merge
          --extensions "GL_EXT_color_buffer_float,GL_EXT_disjoint_timer_query,GL_KHR_debug,GL_NV_conditional_render,GL_OES_texture_float_linear"
          --out-path "${GLAD_OUT}" c --mx
  COMMENT "Generating the glad GL/GLES loader"
  VERBATIM)
add_library(glad_mx STATIC "${GLAD_OUT}/src/gl.c")
target_include_directories(glad_mx SYSTEM PUBLIC "${GLAD_OUT}/include")
# Installed with libtonemap (tonemap_gpu needs it), under a name that says whose it is.
set_target_properties(glad_mx PROPERTIES C_VISIBILITY_PRESET hidden OUTPUT_NAME tonemap_glad)
