find_package(GTest REQUIRED)
include(GoogleTest)

# Paths the tests need: the real images and the tools under test.
set(HDRSHIM_TEST_DEFINITIONS
  TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HDRTM_PATH="$<TARGET_FILE:hdrtm>")

function(hdrshim_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tonemap test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${HDRSHIM_TEST_DEFINITIONS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

add_library(test_support STATIC support/test_support.cpp)
target_include_directories(test_support PUBLIC support)
target_link_libraries(test_support PUBLIC tonemap GTest::gtest nlohmann_json::nlohmann_json PRIVATE OpenEXR::OpenEXR)
target_compile_definitions(test_support PRIVATE ${HDRSHIM_TEST_DEFINITIONS})

hdrshim_test(reference_tests
  reference/luminance_test.cpp
  reference/log_average_test.cpp
  reference/global_operator_test.cpp
  reference/gaussian_test.cpp
  reference/local_operator_test.cpp
  reference/settled_blocks_test.cpp
  reference/color_recovery_test.cpp
  reference/gamut_test.cpp
  reference/expand_test.cpp
  reference/adaptation_test.cpp
  reference/encode_test.cpp
  reference/metrics_test.cpp
  reference/statistics_test.cpp
  reference/params_test.cpp
  reference/pipeline_test.cpp
  reference/gamma_ramp_test.cpp
  reference/operators_test.cpp
  reference/sampling_test.cpp)

# The fast CPU path against the reference, by stage (tonemap/cpu/; its internal simd_math.hpp).
hdrshim_test(cpu_tests
  cpu/simd_math_test.cpp
  cpu/luminance_test.cpp
  cpu/gaussian_test.cpp
  cpu/local_operator_test.cpp
  cpu/color_recovery_test.cpp
  cpu/encode_test.cpp
  cpu/pipeline_test.cpp)
target_include_directories(cpu_tests PRIVATE ${PROJECT_SOURCE_DIR}/tonemap)

hdrshim_test(io_tests
  io/exr_test.cpp
  io/radiance_hdr_test.cpp
  io/pfm_test.cpp
  io/png_test.cpp
  io/atomic_write_test.cpp)
target_link_libraries(io_tests PRIVATE OpenEXR::OpenEXR PkgConfig::STB)

hdrshim_test(hdrtm_tests tools/hdrtm_test.cpp)
add_dependencies(hdrtm_tests hdrtm)
target_compile_definitions(hdrtm_tests PRIVATE HDRSHIM_VERSION="${PROJECT_VERSION}")

add_subdirectory(parameters)

# The peers run once (a CTest fixture); the tests read what it measured.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(PEERS_OUT "${CMAKE_CURRENT_BINARY_DIR}/peers")
set(PEER_IMAGES city forest interior studio sunrise)
list(TRANSFORM PEER_IMAGES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/data/hdr/")
list(TRANSFORM PEER_IMAGES APPEND ".exr")
add_test(NAME peers_run
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/peers/compare_peers.py ${PEER_IMAGES}
          --repeats 1 --hdrtm $<TARGET_FILE:hdrtm> --out ${PEERS_OUT})
set_tests_properties(peers_run PROPERTIES FIXTURES_SETUP peers TIMEOUT 900)

add_executable(peer_tests peers/peers_test.cpp)
target_link_libraries(peer_tests PRIVATE test_support GTest::gtest_main)
target_compile_definitions(peer_tests PRIVATE PEERS_RESULTS="${PEERS_OUT}/results.json")
gtest_discover_tests(peer_tests DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED peers)

# One file per stage, named as the stage's reference test beside it (docs/architecture.md).
hdrshim_test(gpu_tests
  gpu/gpu_test_support.cpp
  gpu/luminance_test.cpp
  gpu/log_average_test.cpp
  gpu/adaptation_test.cpp
  gpu/global_operator_test.cpp
  gpu/gaussian_test.cpp
  gpu/local_operator_test.cpp
  gpu/settled_blocks_test.cpp
  gpu/color_recovery_test.cpp
  gpu/encode_test.cpp
  gpu/gamma_ramp_test.cpp
  gpu/expand_test.cpp
  gpu/gamut_test.cpp
  gpu/sampled_operator_test.cpp
  gpu/sorted_samples_test.cpp
  gpu/pipeline_test.cpp
  gpu/state_guard_test.cpp
  gpu/tm_test.cpp)
target_link_libraries(gpu_tests PRIVATE OpenGL::EGL OpenGL::GL)
# sorted_samples_test reads its internal header (gpu/sorted_samples.hpp).
target_include_directories(gpu_tests PRIVATE ${PROJECT_SOURCE_DIR}/tonemap)

# The tm* API's example program against the CPU reference (its statistics and last frame).
hdrshim_test(tm_example_tests tools/tm_example_test.cpp)
target_link_libraries(tm_example_tests PRIVATE PkgConfig::STB)
target_compile_definitions(tm_example_tests PRIVATE TM_EXAMPLE_PATH="$<TARGET_FILE:tm_example>")
add_dependencies(tm_example_tests tm_example)
add_subdirectory(interpose)
add_subdirectory(install)

# CPU memory under LeakSanitizer (gcc's runtime, liblsan): 200 tm* cycles leave nothing of ours.
add_executable(leak_check gpu/leak_check.cpp)
target_link_libraries(leak_check PRIVATE tonemap)
target_compile_options(leak_check PRIVATE -fsanitize=leak)
target_link_options(leak_check PRIVATE -fsanitize=leak)
set(LSAN_ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/gpu/lsan.supp:print_suppressions=0")
add_test(NAME leak_check COMMAND leak_check)
add_test(NAME leak_check_sees_a_deliberate_leak COMMAND leak_check --leak)
set_tests_properties(leak_check PROPERTIES ENVIRONMENT "${LSAN_ENVIRONMENT}" TIMEOUT 600)
set_tests_properties(leak_check_sees_a_deliberate_leak PROPERTIES ENVIRONMENT "${LSAN_ENVIRONMENT}"
                     PASS_REGULAR_EXPRESSION "LeakSanitizer: detected memory leaks" TIMEOUT 600)

# Stiff and extreme inputs through the reference and the GPU pipeline (docs/stability.md).
hdrshim_test(stability_tests stability/extreme_inputs_test.cpp)

# The global operators beside pfstmo's (docs/operators.md), and their stability.
hdrshim_test(operator_peer_tests peers/operator_peers_test.cpp)

# The extreme inputs beside pfstmo and OpenCV (docs/stability.md's table): ours must be defined
# on every one; the peers are reported. Debian's python3, which has python3-opencv.
find_program(DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DEBIAN_PYTHON)
  add_test(NAME extreme_peers
    COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/peers/extreme_peers.py
            --hdrtm $<TARGET_FILE:hdrtm> --out ${CMAKE_CURRENT_BINARY_DIR}/extreme_peers)
  set_tests_properties(extreme_peers PROPERTIES TIMEOUT 600)
endif()
add_subdirectory(terrain)

# The tm* API with the global operators (tests/api): tmSetOperator reaches the pipeline.
hdrshim_test(tm_operator_tests api/tm_operator_test.cpp)
target_link_libraries(tm_operator_tests PRIVATE OpenGL::EGL OpenGL::GL)
