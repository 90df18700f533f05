# `cmake --install build --prefix PREFIX`: the programs, the shim of each word size, libtonemap
# (static libraries, headers, tonemap.pc), the man pages and the docs, where a distribution
# expects them (GNUInstallDirs, included above: the install test reads its folders). See
# README.md here.

# The launcher preloads ../$LIB/libhdrshim.so beside itself (tools/hdrshim/main.cpp), in the
# build (build/bin) as in the installed tree: the bin folder must be one level below the prefix.
if(NOT CMAKE_INSTALL_BINDIR STREQUAL "bin")
  message(FATAL_ERROR "CMAKE_INSTALL_BINDIR is ${CMAKE_INSTALL_BINDIR}: the launcher finds the "
                      "shim at ../$LIB beside it, so it must be bin")
endif()
install(TARGETS hdrshim_launcher hdrtm hdrterrain RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The shim (and the implementation it loads from its own folder) goes where the dynamic linker's
# $LIB points for its word size, HDRSHIM_LIB_DIR (cmake/Multilib.cmake): PREFIX/lib/<triplet>
# whatever CMAKE_INSTALL_LIBDIR says (plain lib for /usr/local), so that one
# LD_PRELOAD=PREFIX/$LIB/libhdrshim.so serves 64- and 32-bit processes.
install(TARGETS hdrshim hdrshim_impl LIBRARY DESTINATION ${HDRSHIM_LIB_DIR})
if(HDRSHIM_32BIT_BUILT)  # built by the 32-bit configuration into the 64-bit build's lib/
  install(PROGRAMS "${HDRSHIM_32BIT_LIBRARY_DIR}/libhdrshim.so"
                   "${HDRSHIM_32BIT_LIBRARY_DIR}/libhdrshim_impl.so"
          DESTINATION ${HDRSHIM_32BIT_LIB_DIR})
endif()

# libtonemap: static libraries, so tonemap.pc lists them and every library they link, in Libs
# and Requires (not the .private fields, which `pkg-config --libs` leaves out without --static).
install(TARGETS tonemap_files tonemap_io tonemap_cpu tonemap_gpu glad_mx tonemap_reference
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/tonemap/include/tonemap"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The prefix is relative to the .pc file's folder: right for any `cmake --install --prefix`.
file(RELATIVE_PATH TONEMAP_PC_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" TONEMAP_PC_PREFIX "\${pcfiledir}/${TONEMAP_PC_PREFIX}")
configure_file(tonemap.pc.in tonemap.pc @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/tonemap.pc"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Man pages from the programs' --help (Debian's help2man), hdrshim's ENVIRONMENT section from
# the parameter table (man_environment.py reads `hdrtm parameters`, and docs/shim.md for the
# variables outside it).
find_program(HELP2MAN help2man REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(man_dir "${CMAKE_CURRENT_BINARY_DIR}/man")
add_custom_command(
  OUTPUT "${man_dir}/environment.h2m"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${man_dir}"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/man_environment.py"
          "$<TARGET_FILE:hdrtm>" "${PROJECT_SOURCE_DIR}/docs/shim.md"
          "${man_dir}/environment.h2m"
  DEPENDS hdrtm man_environment.py "${PROJECT_SOURCE_DIR}/docs/shim.md"
  COMMENT "hdrshim.1's ENVIRONMENT section, from hdrtm parameters"
  VERBATIM)
# The --library default printed in --help is the build's path: the man page says where it is.
add_custom_command(
  OUTPUT "${man_dir}/hdrshim.1"
  COMMAND "${CMAKE_COMMAND}" -E env "HDRSHIM_LIBRARY=../$LIB/libhdrshim.so beside the launcher"
          "${HELP2MAN}" --no-info --no-discard-stderr "--version-string=${PROJECT_VERSION}"
          "--name=run a program with HDR tone mapping (libhdrshim.so preloaded)"
          "--include=${CMAKE_CURRENT_SOURCE_DIR}/hdrshim.h2m"
          "--include=${man_dir}/environment.h2m" "--output=${man_dir}/hdrshim.1"
          "$<TARGET_FILE:hdrshim_launcher>"
  DEPENDS hdrshim_launcher hdrshim.h2m "${man_dir}/environment.h2m"
  COMMENT "hdrshim.1, from hdrshim --help"
  VERBATIM)
add_custom_command(
  OUTPUT "${man_dir}/hdrtm.1"
  COMMAND "${HELP2MAN}" --no-info --no-discard-stderr "--version-string=${PROJECT_VERSION}"
          "--name=tone-map HDR images and measure the tone mapping"
          "--include=${CMAKE_CURRENT_SOURCE_DIR}/hdrtm.h2m" "--output=${man_dir}/hdrtm.1"
          "$<TARGET_FILE:hdrtm>"
  DEPENDS hdrtm hdrtm.h2m
  COMMENT "hdrtm.1, from hdrtm --help"
  VERBATIM)
add_custom_target(man_pages ALL DEPENDS "${man_dir}/hdrshim.1" "${man_dir}/hdrtm.1")
install(FILES "${man_dir}/hdrshim.1" "${man_dir}/hdrtm.1" DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# The launcher's bash completion: its options (from its --help), then the program's own.
install(FILES hdrshim.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME hdrshim)

# The docs, their pictures, and the example config file.
install(FILES "${PROJECT_SOURCE_DIR}/README.md" DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
