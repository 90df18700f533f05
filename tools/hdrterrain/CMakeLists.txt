add_executable(hdrterrain main.cpp)
target_link_libraries(hdrterrain PRIVATE terrain CLI11::CLI11 Threads::Threads)
