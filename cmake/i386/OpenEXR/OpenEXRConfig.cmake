# OpenEXR::OpenEXR for the 32-bit build. Debian 12's libopenexr-dev is not Multi-Arch: same, so
# the i386 one would remove the amd64 one. The 32-bit build therefore links the i386 runtime
# libraries (libopenexr-3-1-30:i386, which installs beside the amd64 one) with the headers of
# the installed libopenexr-dev: the i386 package's headers are byte for byte the same (checked:
# `apt-get download libopenexr-dev:i386`, `dpkg-deb -x`, `diff -r` against /usr/include/OpenEXR).
# Imath likewise (libimath-3-1-29:i386; the i386 libimath-dev's config names PyImath files that
# only python3-imath:i386 would bring).
if(TARGET OpenEXR::OpenEXR)
  return()
endif()
set(_hdrshim_exr_dir "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}")
add_library(OpenEXR::OpenEXR INTERFACE IMPORTED)
foreach(_hdrshim_part OpenEXR OpenEXRCore IlmThread Iex Imath)
  file(GLOB _hdrshim_found "${_hdrshim_exr_dir}/lib${_hdrshim_part}-3_*.so.[0-9]*")
  list(FILTER _hdrshim_found EXCLUDE REGEX "\\.so\\.[0-9]+\\.")  # the soname, not the full version
  list(LENGTH _hdrshim_found _hdrshim_count)
  if(NOT _hdrshim_count EQUAL 1)
    set(OpenEXR_FOUND FALSE)
    set(OpenEXR_NOT_FOUND_MESSAGE
        "no single i386 lib${_hdrshim_part} in ${_hdrshim_exr_dir} (install libopenexr-3-1-30:i386 libimath-3-1-29:i386)")
    return()
  endif()
  add_library(hdrshim_i386::${_hdrshim_part} SHARED IMPORTED)
  set_target_properties(hdrshim_i386::${_hdrshim_part} PROPERTIES IMPORTED_LOCATION "${_hdrshim_found}")
  target_link_libraries(OpenEXR::OpenEXR INTERFACE hdrshim_i386::${_hdrshim_part})
endforeach()
if(NOT EXISTS /usr/include/OpenEXR/ImfRgbaFile.h OR NOT EXISTS /usr/include/Imath/half.h)
  set(OpenEXR_FOUND FALSE)
  set(OpenEXR_NOT_FOUND_MESSAGE
      "no OpenEXR or Imath headers in /usr/include (install libopenexr-dev and libimath-dev)")
  return()
endif()
target_include_directories(OpenEXR::OpenEXR INTERFACE /usr/include/OpenEXR /usr/include/Imath)
set(OpenEXR_VERSION 3.1)
