# frame_loop: the GLX program shim_bench.py times with and without the shim.
add_executable(frame_loop frame_loop.c)
target_link_libraries(frame_loop PRIVATE OpenGL::GL X11::X11 m)
# controls_cost: the keys' and live reload's primitives, timed (shim_bench.py's controls section).
add_executable(controls_cost controls_cost.c)
target_link_libraries(controls_cost PRIVATE X11::X11)
# upload_loop: the texture uploads of its textures section (texture packs' hashing, dumps, packs).
add_executable(upload_loop upload_loop.c)
target_link_libraries(upload_loop PRIVATE OpenGL::GL X11::X11)
