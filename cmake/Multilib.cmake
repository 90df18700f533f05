# Where the shim's libraries land, and the 32-bit build beside the 64-bit one.
#
# The libraries go to ${HDRSHIM_LIBRARY_ROOT}/<what the dynamic linker's $LIB expands to for this
# ABI>: Debian's ld.so expands $LIB to lib/<multiarch triplet> (lib/x86_64-linux-gnu, and
# lib/i386-linux-gnu in a 32-bit process), so one LD_PRELOAD of ROOT/$LIB/libhdrshim.so serves
# the 64- and the 32-bit programs of a process tree (a 64-bit launcher starting a 32-bit game).
# Elsewhere (no multiarch triplet) they go to ROOT/lib and are preloaded by their plain path.
if(NOT DEFINED HDRSHIM_LIBRARY_ROOT)  # the 32-bit build is given the 64-bit build's
  set(HDRSHIM_LIBRARY_ROOT "${PROJECT_BINARY_DIR}")
endif()
if(CMAKE_LIBRARY_ARCHITECTURE)
  set(HDRSHIM_LIB_DIR "lib/${CMAKE_LIBRARY_ARCHITECTURE}")
  set(HDRSHIM_PRELOAD_DIR "$LIB")
else()
  set(HDRSHIM_LIB_DIR "lib")
  set(HDRSHIM_PRELOAD_DIR "lib")
endif()
set(HDRSHIM_LIBRARY_DIR "${HDRSHIM_LIBRARY_ROOT}/${HDRSHIM_LIB_DIR}")

# The 32-bit shim and test programs: a second configuration of this tree (HDRSHIM_SHIM_ONLY,
# cmake/i386-linux-gnu.cmake) built as part of this one, into i386/, its libraries beside ours.
set(HDRSHIM_32BIT AUTO CACHE STRING
    "Also build the 32-bit shim: ON, OFF, or AUTO (when gcc -m32 links the i386 GL libraries)")
set_property(CACHE HDRSHIM_32BIT PROPERTY STRINGS AUTO ON OFF)

function(hdrshim_add_32bit_build)
  if(HDRSHIM_SHIM_ONLY OR HDRSHIM_32BIT STREQUAL "OFF" OR NOT CMAKE_SIZEOF_VOID_P EQUAL 8
     OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    return()
  endif()
  # Can we build and link a 32-bit GL program, and is OpenEXR's i386 runtime there?
  file(GLOB exr32 "/usr/lib/i386-linux-gnu/libOpenEXR-3_*.so.*")
  try_compile(links32 "${CMAKE_BINARY_DIR}/multilib-check"
              SOURCES "${PROJECT_SOURCE_DIR}/cmake/multilib_check.c"
              COMPILE_DEFINITIONS -m32
              LINK_OPTIONS -m32
              LINK_LIBRARIES GL EGL GLESv2 OSMesa X11
              OUTPUT_VARIABLE log)
  if(NOT links32 OR NOT exr32)
    set(why "gcc -m32 cannot link the i386 GL and X11 libraries, or OpenEXR's i386 runtime is missing (scripts/setup installs them)")
    if(HDRSHIM_32BIT STREQUAL "ON")
      message(FATAL_ERROR "HDRSHIM_32BIT=ON, but ${why}")
    endif()
    message(STATUS "The 32-bit shim is not built: ${why}")
    return()
  endif()
  include(ExternalProject)
  ExternalProject_Add(hdrshim_32bit
    SOURCE_DIR "${PROJECT_SOURCE_DIR}"
    BINARY_DIR "${PROJECT_BINARY_DIR}/i386"
    CMAKE_ARGS
      "-DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/i386-linux-gnu.cmake"
      "-DCMAKE_C_COMPILER=${CMAKE_C_COMPILER}" "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
      "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}" "-DHDRSHIM_WERROR=${HDRSHIM_WERROR}"
      -DHDRSHIM_SHIM_ONLY=ON -DHDRSHIM_32BIT=OFF -DBUILD_TESTING=OFF
      "-DHDRSHIM_LIBRARY_ROOT=${HDRSHIM_LIBRARY_ROOT}"
      # The HUD's atlas, made by our generator (interpose/CMakeLists.txt)
      "-DHDRSHIM_HUD_FONT_SOURCE=${PROJECT_BINARY_DIR}/interpose/hud_font.cpp"
    BUILD_ALWAYS TRUE  # its own build system knows what changed
    INSTALL_COMMAND "")
  add_dependencies(hdrshim_32bit hdrshim_hud_font)
  # Where the 32-bit build's HDRSHIM_LIBRARY_DIR is (its toolchain file's multiarch triplet).
  set(HDRSHIM_32BIT_LIB_DIR lib/i386-linux-gnu PARENT_SCOPE)  # below the root, as installed
  set(library_dir "${HDRSHIM_LIBRARY_ROOT}/lib/i386-linux-gnu")
  set(HDRSHIM_32BIT_BUILT TRUE PARENT_SCOPE)
  set(HDRSHIM_32BIT_LIBRARY_DIR "${library_dir}" PARENT_SCOPE)
  set(HDRSHIM_32BIT_PROGRAMS_DIR "${PROJECT_BINARY_DIR}/i386/tests/interpose/programs" PARENT_SCOPE)
  message(STATUS "The 32-bit shim is built too (i386/, libraries in ${library_dir})")
endfunction()
