cmake_minimum_required(VERSION 3.25)
project(hdrshim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(HDRSHIM_WERROR "Treat compiler warnings as errors" OFF)
# The 32-bit build (cmake/Multilib.cmake) needs the interposer and its test programs alone.
option(HDRSHIM_SHIM_ONLY "Build only libtonemap, the interposer and its test programs" OFF)
add_compile_options(-Wall -Wextra)
if(HDRSHIM_WERROR)
  add_compile_options(-Werror)
endif()

find_package(OpenEXR 3 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # the PNG writer's zlib stream
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(X11 REQUIRED)  # headers for the GLX hooks; libX11 itself is the program's

find_package(OpenGL REQUIRED COMPONENTS EGL)
find_library(GLESV2_LIBRARY GLESv2 REQUIRED)  # FindOpenGL of CMake 3.25 has no GLES3 component
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(Glad)
include(EmbedShaders)
include(Multilib)

if(NOT HDRSHIM_SHIM_ONLY)
  find_package(TIFF REQUIRED)  # for tonemap_files: read-only float TIFF (Luminance HDR's)
endif()
add_subdirectory(tonemap)
add_subdirectory(interpose)
if(HDRSHIM_SHIM_ONLY)
  add_subdirectory(tests/interpose/programs)
  return()
endif()

find_package(CLI11 REQUIRED CONFIG)
add_subdirectory(terrain)
hdrshim_add_32bit_build()
add_subdirectory(tools)
include(GNUInstallDirs)
add_subdirectory(install)  # the install rules, the man pages and tonemap.pc

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
