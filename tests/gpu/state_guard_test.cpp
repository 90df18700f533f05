// The state guard (gpu/state_guard.cpp): running the pipeline in a context leaves the
// context's GL state as it was.
#include <gtest/gtest.h>

#include <EGL/egl.h>
#include <GLES3/gl3.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gl_state.hpp"
#include "test_support.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"

namespace {

using gl_state::set_application_state;
using gl_state::Snapshot;
using gl_state::snapshot;
using tonemap::gpu::GlApi;

class GpuState : public ::testing::TestWithParam<GlApi> {};

TEST_P(GpuState, ProcessingLeavesTheApplicationsStateAndNoError) {
  auto context = tonemap::gpu::HeadlessContext::create(GetParam());
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  set_application_state();
  ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  const Snapshot before = snapshot();
  ASSERT_GE(gl_state::value_count(before), 100u);
  RecordProperty("values", static_cast<int>(gl_state::value_count(before)));
  ASSERT_NE(before.at("program")[0], 0);
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/studio.exr"));
  for (const char* zones : {"0", "8", "auto"}) {
    tonemap::ToneMapParams params;
    params.set_zones(zones);
    pipeline->set_parameters(params, {}, tonemap::gpu::Precision::Fp16,
                             tonemap::gpu::BlurMethod::Pyramid);
    pipeline->process_linear(image, 0.0, true);
    pipeline->process_srgb8(image, 0.01, false, true, 1);
  }
  pipeline->read_stage(tonemap::gpu::Stage::LocalLuminance);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  const Snapshot after = snapshot();
  for (const auto& [name, value] : before) EXPECT_EQ(after.at(name), value) << name;
}

INSTANTIATE_TEST_SUITE_P(Apis, GpuState, ::testing::Values(GlApi::OpenGL, GlApi::OpenGLES),
                         [](const auto& info) {
                           return info.param == GlApi::OpenGL ? "GL" : "GLES";
                         });

}  // namespace
