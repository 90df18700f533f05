# frame_loop: the GLX program shim_bench.py times with and without the shim.
add_executable(frame_loop frame_loop.c)
target_link_libraries(frame_loop PRIVATE OpenGL::GL X11::X11 m)
# upload_loop: the texture uploads of its textures section (texture packs' hashing, dumps, packs).
add_executable(upload_loop upload_loop.c)
target_link_libraries(upload_loop PRIVATE OpenGL::GL X11::X11)
