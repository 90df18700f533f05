# The interposer end to end: our own small GLX, EGL, OSMesa, dlopen and SDL2 programs, and
# Debian's glxgears, glmark2 and ioquake3, run under libhdrshim.so (windows on an Xvfb started
# once as a CTest fixture), checked from the outside: exit codes, captures against the CPU
# reference, statistics, exports.
add_subdirectory(programs)

# The implementation's pieces without the front or GL, from its static library (unit/).
find_package(Threads REQUIRED)
add_executable(shim_unit_tests unit/context_registry_test.cpp unit/redirected_framebuffer_test.cpp
                               unit/texture_upload_test.cpp)
target_link_libraries(shim_unit_tests PRIVATE hdrshim_impl_code GTest::gtest_main Threads::Threads
                                              PkgConfig::XXHASH)
gtest_discover_tests(shim_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

set(XVFB_STATE "${CMAKE_CURRENT_BINARY_DIR}/xvfb")
add_test(NAME xvfb_start COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh start ${XVFB_STATE})
add_test(NAME xvfb_stop COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh stop ${XVFB_STATE})
set_tests_properties(xvfb_start PROPERTIES FIXTURES_SETUP xvfb)
set_tests_properties(xvfb_stop PROPERTIES FIXTURES_CLEANUP xvfb)

add_executable(interpose_tests interpose_test.cpp ioquake3_test.cpp hdr_scene_test.cpp hud_test.cpp
                               operator_test.cpp texture_pack_test.cpp
                               shim_test_support.cpp fixed_function_lighting.cpp)
target_include_directories(interpose_tests PRIVATE ${PROJECT_SOURCE_DIR}/interpose)
target_link_libraries(interpose_tests PRIVATE tonemap test_support GTest::gtest_main PkgConfig::STB
                      nlohmann_json::nlohmann_json PkgConfig::XXHASH)
add_dependencies(interpose_tests hdrshim hdrshim_impl hdrshim_launcher hdr_scene other_interposer
                 osmesa_scene glx_scene egl_scene dlopen_scene sdl_scene state_probe fb0_probe
                 window_reads_probe lit_sphere gamma_ramp_probe textured_quad)
target_compile_definitions(interpose_tests PRIVATE
  ${HDRSHIM_TEST_DEFINITIONS}
  SHIM_PATH="$<TARGET_FILE:hdrshim>"
  LAUNCHER_PATH="$<TARGET_FILE:hdrshim_launcher>"
  HDR_SCENE_PATH="$<TARGET_FILE:hdr_scene>"
  PROGRAMS_DIR="${CMAKE_CURRENT_BINARY_DIR}/programs"
  XVFB_DISPLAY_FILE="${XVFB_STATE}.display"
  XVFB_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh")
if(HDRSHIM_32BIT_BUILT)  # the same programs and shim, 32-bit (cmake/Multilib.cmake)
  add_dependencies(interpose_tests hdrshim_32bit)
  target_compile_definitions(interpose_tests PRIVATE
    SHIM32_PATH="${HDRSHIM_32BIT_LIBRARY_DIR}/libhdrshim.so"
    PROGRAMS32_DIR="${HDRSHIM_32BIT_PROGRAMS_DIR}")
endif()
gtest_discover_tests(interpose_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED xvfb)

# frame_loop (tools/shim_bench), the program shim_bench.py times: it runs and prints its
# numbers with and without the shim, and the shim tone-maps every frame of it.
add_test(NAME frame_loop_smoke
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/frame_loop_smoke.py
                 $<TARGET_FILE:frame_loop> $<TARGET_FILE:hdrshim> ${XVFB_STATE}.display)
set_tests_properties(frame_loop_smoke PROPERTIES FIXTURES_REQUIRED xvfb TIMEOUT 120)

# shim_bench.py itself, every section at small sizes in one round (it starts its own Xvfb):
# it runs and its JSON holds every row the Cost section of docs/shim.md prints.
add_test(NAME shim_bench_smoke
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/shim_bench_smoke.py
                 ${PROJECT_SOURCE_DIR}/tools/shim_bench/shim_bench.py ${PROJECT_BINARY_DIR})
set_tests_properties(shim_bench_smoke PROPERTIES TIMEOUT 300)
