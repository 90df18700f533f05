# The 32-bit x86 build of the interposer on a Debian multiarch host: gcc -m32 with the i386
# libraries of `dpkg --add-architecture i386` (scripts/setup installs them). It is not a cross
# build (same system, same compiler), so CMake's own checks run as usual.
set(CMAKE_C_FLAGS_INIT "-m32")
set(CMAKE_CXX_FLAGS_INIT "-m32")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-m32")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-m32")
set(CMAKE_MODULE_LINKER_FLAGS_INIT "-m32")
set(CMAKE_LIBRARY_ARCHITECTURE i386-linux-gnu)
# Nothing of the 64-bit system may be picked up: its libraries, package configs and .pc files.
set(CMAKE_IGNORE_PATH /usr/lib/x86_64-linux-gnu /lib/x86_64-linux-gnu
    /usr/lib/x86_64-linux-gnu/cmake /usr/lib/x86_64-linux-gnu/pkgconfig)
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/i386-linux-gnu/pkgconfig:/usr/share/pkgconfig")
# OpenEXR's -dev package cannot be installed for both architectures (see i386/OpenEXR/).
set(OpenEXR_DIR "${CMAKE_CURRENT_LIST_DIR}/i386/OpenEXR" CACHE PATH "OpenEXR for the i386 build")
