add_executable(tm_example tm_example.c)
target_link_libraries(tm_example PRIVATE tonemap OpenGL::EGL ${GLESV2_LIBRARY} PkgConfig::STB)
