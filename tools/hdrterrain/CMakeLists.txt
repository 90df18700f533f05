add_executable(hdrterrain main.cpp texture_image.cpp gl_context.cpp frame_selection.cpp
                          flight_window.cpp render_command.cpp render_bench.cpp)
target_include_directories(hdrterrain PRIVATE ../hdrtm)  # command_line.hpp, as the launcher
target_link_libraries(hdrterrain PRIVATE terrain terrain_render PkgConfig::OSMESA OpenGL::GLX OpenGL::OpenGL X11::X11 tonemap_files CLI11::CLI11 PkgConfig::STB Threads::Threads nlohmann_json::nlohmann_json)
