# The interposer end to end: our own small GLX, EGL, OSMesa, dlopen and SDL2 programs, and
# Debian's glxgears and glmark2, run under libhdrshim.so (windows on an Xvfb started once as a
# CTest fixture), checked from the outside: exit codes, captures against the CPU reference,
# statistics, exports.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)
find_library(DL_LIBRARY dl)

function(scene_program name)
  add_executable(${name} programs/${name}.c)
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()
scene_program(osmesa_scene PkgConfig::OSMESA Threads::Threads)
scene_program(glx_scene OpenGL::GL X11::X11 m)
scene_program(egl_scene OpenGL::EGL ${GLESV2_LIBRARY} X11::X11)
scene_program(dlopen_scene X11::X11 ${DL_LIBRARY})  # not libGL: it loads it itself
scene_program(sdl_scene PkgConfig::SDL2)
scene_program(fb0_probe OpenGL::GL X11::X11)
scene_program(window_reads_probe OpenGL::GL X11::X11 m)
add_executable(state_probe programs/state_probe.cpp)
target_link_libraries(state_probe PRIVATE OpenGL::GL X11::X11)

set(XVFB_STATE "${CMAKE_CURRENT_BINARY_DIR}/xvfb")
add_test(NAME xvfb_start COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh start ${XVFB_STATE})
add_test(NAME xvfb_stop COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh stop ${XVFB_STATE})
set_tests_properties(xvfb_start PROPERTIES FIXTURES_SETUP xvfb)
set_tests_properties(xvfb_stop PROPERTIES FIXTURES_CLEANUP xvfb)

add_executable(interpose_tests interpose_test.cpp)
target_include_directories(interpose_tests PRIVATE ${PROJECT_SOURCE_DIR}/interpose)
target_link_libraries(interpose_tests PRIVATE tonemap test_support GTest::gtest_main PkgConfig::STB
                      nlohmann_json::nlohmann_json)
add_dependencies(interpose_tests hdrshim hdrshim_impl hdrshim_launcher osmesa_scene glx_scene
                 egl_scene dlopen_scene sdl_scene state_probe fb0_probe
                 window_reads_probe)
target_compile_definitions(interpose_tests PRIVATE
  ${HDRSHIM_TEST_DEFINITIONS}
  SHIM_PATH="$<TARGET_FILE:hdrshim>"
  LAUNCHER_PATH="$<TARGET_FILE:hdrshim_launcher>"
  PROGRAMS_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  XVFB_DISPLAY_FILE="${XVFB_STATE}.display")
gtest_discover_tests(interpose_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED xvfb)

# The demo's scene program under the shim (what scripts/demo runs), headless, short.
add_test(NAME hdr_scene_under_shim
  COMMAND $<TARGET_FILE:hdrshim_launcher> --dt 0.0333 --stats ${CMAKE_CURRENT_BINARY_DIR}/hdr_scene.jsonl
          -- $<TARGET_FILE:hdr_scene> ${CMAKE_CURRENT_BINARY_DIR}/hdr_scene.png 1 30 10)
set_tests_properties(hdr_scene_under_shim PROPERTIES PASS_REGULAR_EXPRESSION "30 frames, 3 in")
