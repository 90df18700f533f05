# The i386 runtime libraries found by OpenEXRConfig.cmake are OpenEXR 3 (libopenexr-3-1-30).
set(PACKAGE_VERSION 3.1)
if(PACKAGE_FIND_VERSION_MAJOR EQUAL 3)
  set(PACKAGE_VERSION_COMPATIBLE TRUE)
endif()
