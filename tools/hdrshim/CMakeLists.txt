# The launcher lands in ${PROJECT_BINARY_DIR}/bin, so that ../$LIB/libhdrshim.so is the shim
# (cmake/Multilib.cmake).
add_executable(hdrshim_launcher main.cpp)
target_include_directories(hdrshim_launcher PRIVATE ../hdrtm)
target_link_libraries(hdrshim_launcher PRIVATE tonemap CLI11::CLI11)
set_target_properties(hdrshim_launcher PROPERTIES OUTPUT_NAME hdrshim RUNTIME_OUTPUT_DIRECTORY
                                                                   "${PROJECT_BINARY_DIR}/bin")
target_compile_definitions(hdrshim_launcher PRIVATE HDRSHIM_VERSION="${PROJECT_VERSION}"
                                                   HDRSHIM_LIB_DIR="${HDRSHIM_LIB_DIR}"
                                                   HDRSHIM_PRELOAD_DIR="${HDRSHIM_PRELOAD_DIR}")
