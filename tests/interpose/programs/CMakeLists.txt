# The interposer's test programs: small GLX, EGL, OSMesa, dlopen and SDL2 programs that know
# nothing of the shim. The 32-bit build (cmake/Multilib.cmake) builds them too, but SDL2.
find_package(Threads REQUIRED)
find_library(DL_LIBRARY dl)

function(scene_program name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()
# The GLX programs that draw into a window of an FBConfig share its set-up (glx_window.c).
function(glx_window_program name source)
  add_executable(${name} ${source} glx_window.c)
  target_link_libraries(${name} PRIVATE OpenGL::GL X11::X11 ${ARGN})
endfunction()
scene_program(osmesa_scene PkgConfig::OSMESA Threads::Threads)
glx_window_program(glx_scene glx_scene.c m)
scene_program(egl_scene OpenGL::EGL ${GLESV2_LIBRARY} X11::X11)
scene_program(dlopen_scene X11::X11 ${DL_LIBRARY})  # not libGL: it loads it itself
glx_window_program(fb0_probe fb0_probe.c)
glx_window_program(window_reads_probe window_reads_probe.c m)
glx_window_program(state_probe state_probe.cpp)
glx_window_program(lit_sphere lit_sphere.c m)
glx_window_program(textured_quad textured_quad.c)
add_library(other_interposer MODULE other_interposer.c)
target_link_libraries(other_interposer PRIVATE ${DL_LIBRARY})
set_target_properties(other_interposer PROPERTIES PREFIX "")
if(NOT HDRSHIM_SHIM_ONLY)
  pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)
  scene_program(sdl_scene PkgConfig::SDL2)
  # 64-bit only: the i386 XRandR and XF86VidMode libraries are not among the 32-bit packages.
  pkg_check_modules(GAMMA_LIBS REQUIRED IMPORTED_TARGET xrandr xxf86vm)
  glx_window_program(gamma_ramp_probe gamma_ramp_probe.c PkgConfig::GAMMA_LIBS m)
endif()
