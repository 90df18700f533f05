add_executable(hdrterrain main.cpp texture_image.cpp)
target_link_libraries(hdrterrain PRIVATE terrain tonemap_files CLI11::CLI11 PkgConfig::STB Threads::Threads)
