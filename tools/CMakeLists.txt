add_subdirectory(hdrtm)
add_subdirectory(tm_example)
add_subdirectory(hdrshim)
add_subdirectory(hdr_scene)
