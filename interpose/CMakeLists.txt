# libhdrshim.so (front/, libc only, what LD_PRELOAD names) and libhdrshim_impl.so (impl/, the
# interposer proper, loaded privately by the front). Both land in HDRSHIM_LIBRARY_DIR (the
# build's lib/x86_64-linux-gnu, or lib/i386-linux-gnu in the 32-bit build: cmake/Multilib.cmake),
# next to each other, where the front looks for the implementation.

add_library(hdrshim SHARED front/front.c)
target_include_directories(hdrshim PRIVATE .)
set_target_properties(hdrshim PROPERTIES C_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY
                                                                 "${HDRSHIM_LIBRARY_DIR}")
target_compile_options(hdrshim PRIVATE -O2)  # the dlsym jump and forwarders stay tiny
target_link_options(hdrshim PRIVATE -Wl,--no-undefined -Wl,-z,now)

# The environment's settings and the log, apart so that a unit test links them
# (tests/parameters); inside the implementation they stay hidden like the rest.
add_library(hdrshim_settings STATIC impl/settings.cpp impl/log.cpp)
target_include_directories(hdrshim_settings PUBLIC impl)
target_link_libraries(hdrshim_settings PUBLIC tonemap)
set_target_properties(hdrshim_settings PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                  CXX_VISIBILITY_PRESET hidden
                                                  VISIBILITY_INLINES_HIDDEN ON)

add_library(hdrshim_impl SHARED
  impl/entry.cpp
  impl/real.cpp
  impl/context.cpp
  impl/redirect.cpp
  impl/frame_output.cpp
  impl/glx.cpp
  impl/egl.cpp
  impl/osmesa.cpp
  impl/gl_hooks.cpp
  impl/window_reads.cpp
)
target_include_directories(hdrshim_impl PRIVATE . impl)
target_link_libraries(hdrshim_impl PRIVATE hdrshim_settings tonemap glad_mx nlohmann_json::nlohmann_json)
set_target_properties(hdrshim_impl PROPERTIES CXX_VISIBILITY_PRESET hidden
                                              VISIBILITY_INLINES_HIDDEN ON
                                              LIBRARY_OUTPUT_DIRECTORY "${HDRSHIM_LIBRARY_DIR}")
# Our own symbols bind to ourselves, whatever else the process defines.
target_link_options(hdrshim_impl PRIVATE -Wl,-Bsymbolic -Wl,--exclude-libs,ALL -Wl,-z,now)
