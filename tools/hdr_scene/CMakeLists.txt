# hdr_scene: the demo's HDR scene program (plain OpenGL through OSMesa, no knowledge of the shim).
add_executable(hdr_scene hdr_scene.c)
target_link_libraries(hdr_scene PRIVATE PkgConfig::OSMESA PkgConfig::STB)
