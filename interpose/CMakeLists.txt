# libhdrshim.so (front/, libc only, what LD_PRELOAD names) and libhdrshim_impl.so (impl/, the
# interposer proper, loaded privately by the front). Both land in HDRSHIM_LIBRARY_DIR (the
# build's lib/x86_64-linux-gnu, or lib/i386-linux-gnu in the 32-bit build: cmake/Multilib.cmake),
# next to each other, where the front looks for the implementation. Each has a version script:
# the front exports the interposed names alone, the implementation its entry point alone.

# The front's version script, from the hook list itself (front/libhdrshim.map.in).
set(front_map "${CMAKE_CURRENT_BINARY_DIR}/libhdrshim.map")
add_custom_command(
  OUTPUT "${front_map}"
  COMMAND "${CMAKE_C_COMPILER}" -E -P -x c -imacros "${CMAKE_CURRENT_SOURCE_DIR}/hooks.h"
          "${CMAKE_CURRENT_SOURCE_DIR}/front/libhdrshim.map.in" -o "${front_map}"
  DEPENDS hooks.h front/libhdrshim.map.in
  COMMENT "The version script of libhdrshim.so, from hooks.h")
add_library(hdrshim SHARED front/front.c "${front_map}")
target_include_directories(hdrshim PRIVATE .)
set_target_properties(hdrshim PROPERTIES C_VISIBILITY_PRESET hidden
                                         LIBRARY_OUTPUT_DIRECTORY "${HDRSHIM_LIBRARY_DIR}"
                                         LINK_DEPENDS "${front_map}")
target_compile_options(hdrshim PRIVATE -O2)  # the dlsym jump and forwarders stay tiny
target_link_options(hdrshim PRIVATE -Wl,--no-undefined -Wl,-z,now
                    "-Wl,--version-script=${front_map}")

# The environment's settings and the log, apart so that a unit test links them
# (tests/parameters); inside the implementation they stay hidden like the rest.
add_library(hdrshim_settings STATIC impl/settings.cpp impl/config_files.cpp impl/live_settings.cpp
                                    impl/log.cpp)
target_include_directories(hdrshim_settings PUBLIC impl)
target_link_libraries(hdrshim_settings PUBLIC tonemap_gpu)
set_target_properties(hdrshim_settings PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                  CXX_VISIBILITY_PRESET hidden
                                                  VISIBILITY_INLINES_HIDDEN ON)

# The HUD's font, rasterised at build time (hud_font/README.md) by a generator that runs on the
# build machine. The atlas is data, the same for every ABI: the 32-bit build is handed the 64-bit
# build's (HDRSHIM_HUD_FONT_SOURCE, cmake/Multilib.cmake), since a 64-bit kernel need not run
# i386 programs.
if(HDRSHIM_HUD_FONT_SOURCE)
  set(hud_font "${HDRSHIM_HUD_FONT_SOURCE}")
  set_source_files_properties("${hud_font}" PROPERTIES GENERATED TRUE)
else()
  find_file(HDRSHIM_HUD_FONT DejaVuSansMono.ttf PATHS /usr/share/fonts/truetype/dejavu
            DOC "The HUD's TrueType font (Debian: fonts-dejavu-core)")
  if(NOT HDRSHIM_HUD_FONT)
    message(FATAL_ERROR "DejaVuSansMono.ttf not found: install fonts-dejavu-core (scripts/setup) "
                        "or set HDRSHIM_HUD_FONT to a monospace TrueType font")
  endif()
  add_executable(make_hud_font hud_font/make_hud_font.c)
  target_link_libraries(make_hud_font PRIVATE m)  # stb_truetype: header-only
  set(hud_font "${CMAKE_CURRENT_BINARY_DIR}/hud_font.cpp")
  add_custom_command(
    OUTPUT "${hud_font}"
    COMMAND make_hud_font "${HDRSHIM_HUD_FONT}" 16 "${hud_font}"
    DEPENDS make_hud_font "${HDRSHIM_HUD_FONT}"
    COMMENT "The HUD's glyph atlas, from ${HDRSHIM_HUD_FONT}")
  add_custom_target(hdrshim_hud_font DEPENDS "${hud_font}")
endif()

# The implementation's code, a static library: libhdrshim_impl.so is it and its entry point,
# and the unit tests (tests/interpose/unit) link it without going through the front.
add_library(hdrshim_impl_code STATIC
  impl/real.cpp
  impl/context.cpp
  impl/redirected_framebuffer.cpp
  impl/scissor_off.cpp
  impl/redirect.cpp
  impl/gamma_ramp.cpp
  impl/keys.cpp
  impl/frame_output.cpp
  impl/glx.cpp
  impl/egl.cpp
  impl/osmesa.cpp
  impl/gl_hooks.cpp
  impl/window_reads.cpp
  impl/hud.cpp
  impl/texture_upload.cpp
  impl/texture_dump.cpp
  impl/texture_pack.cpp
  impl/texture_hooks.cpp
  impl/texture_storage.cpp
  "${hud_font}"
)
target_include_directories(hdrshim_impl_code PUBLIC . impl)
# Texture packs: xxHash's XXH3 inlined (header only: nothing of it is exported or loaded), and
# libsquish for the S3TC textures a dump decodes. Debian's libsquish.pc names an include
# directory of /include, which CMake refuses: found by hand (as terrain/ does).
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET GLOBAL libxxhash)  # the tests link its library
find_path(SQUISH_INCLUDE_DIR squish.h REQUIRED)
find_library(SQUISH_LIBRARY squish REQUIRED)
target_include_directories(hdrshim_impl_code PRIVATE ${XXHASH_INCLUDE_DIRS} ${SQUISH_INCLUDE_DIR})
target_link_libraries(hdrshim_impl_code PRIVATE ${SQUISH_LIBRARY})
target_link_libraries(hdrshim_impl_code PUBLIC hdrshim_settings tonemap_gpu tonemap_io glad_mx
                                               nlohmann_json::nlohmann_json)
set_target_properties(hdrshim_impl_code PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                   VISIBILITY_INLINES_HIDDEN ON)

set(impl_map "${CMAKE_CURRENT_SOURCE_DIR}/impl/libhdrshim_impl.map")
add_library(hdrshim_impl SHARED impl/entry.cpp)
target_link_libraries(hdrshim_impl PRIVATE hdrshim_impl_code)
set_target_properties(hdrshim_impl PROPERTIES CXX_VISIBILITY_PRESET hidden
                                              VISIBILITY_INLINES_HIDDEN ON
                                              LIBRARY_OUTPUT_DIRECTORY "${HDRSHIM_LIBRARY_DIR}"
                                              LINK_DEPENDS "${impl_map}")
# Our own symbols bind to ourselves, whatever else the process defines; and every one is
# resolved at link time (a symbol missing from a static library would otherwise make the
# front's dlopen fail in the program, which then runs without tone mapping).
target_link_options(hdrshim_impl PRIVATE -Wl,-Bsymbolic -Wl,-z,now -Wl,--no-undefined
                    "-Wl,--version-script=${impl_map}")
