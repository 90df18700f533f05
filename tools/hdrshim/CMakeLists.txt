# The launcher lands in ${PROJECT_BINARY_DIR}/bin, so that ../lib/libhdrshim.so is the shim.
add_executable(hdrshim_launcher main.cpp)
target_include_directories(hdrshim_launcher PRIVATE ../hdrtm)
target_link_libraries(hdrshim_launcher PRIVATE tonemap CLI11::CLI11)
set_target_properties(hdrshim_launcher PROPERTIES OUTPUT_NAME hdrshim RUNTIME_OUTPUT_DIRECTORY
                                                                   "${PROJECT_BINARY_DIR}/bin")
