# `cmake --install` into a temporary prefix, and programs run from there (install_test.sh).
# It installs the whole build, so it needs everything built (what `ninja` builds by default).
if(HDRSHIM_32BIT_BUILT)
  set(shim32_dir ${HDRSHIM_32BIT_LIB_DIR})
  set(osmesa_scene32 "${HDRSHIM_32BIT_PROGRAMS_DIR}/osmesa_scene")
endif()
add_test(NAME install_and_run
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh" "${CMAKE_COMMAND}"
          "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}" "${CMAKE_INSTALL_LIBDIR}"
          "${HDRSHIM_LIB_DIR}" "${HDRSHIM_PRELOAD_DIR}" "${shim32_dir}"
          "$<TARGET_FILE:osmesa_scene>" ${osmesa_scene32})
set_tests_properties(install_and_run PROPERTIES TIMEOUT 300)
