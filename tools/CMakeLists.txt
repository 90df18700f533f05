add_subdirectory(hdrtm)
