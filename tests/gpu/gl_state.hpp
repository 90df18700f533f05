// An application's worth of GL state, set and read back, for the state-preservation tests.
#pragma once

#include <EGL/egl.h>
#include <GLES3/gl3.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace gl_state {

using Snapshot = std::map<std::string, std::vector<GLint>>;

// The state an application could have set and the pipeline's passes touch or might touch.
inline Snapshot snapshot() {
  Snapshot s;
  auto ints = [&](const char* name, GLenum e, int n) {
    std::vector<GLint> v(n);
    glGetIntegerv(e, v.data());
    s[name] = v;
  };
  ints("program", GL_CURRENT_PROGRAM, 1);
  ints("vao", GL_VERTEX_ARRAY_BINDING, 1);
  ints("draw fbo", GL_DRAW_FRAMEBUFFER_BINDING, 1);
  ints("read fbo", GL_READ_FRAMEBUFFER_BINDING, 1);
  ints("active texture", GL_ACTIVE_TEXTURE, 1);
  ints("viewport", GL_VIEWPORT, 4);
  ints("scissor box", GL_SCISSOR_BOX, 4);
  ints("pack buffer", GL_PIXEL_PACK_BUFFER_BINDING, 1);
  ints("unpack buffer", GL_PIXEL_UNPACK_BUFFER_BINDING, 1);
  ints("array buffer", GL_ARRAY_BUFFER_BINDING, 1);
  ints("renderbuffer", GL_RENDERBUFFER_BINDING, 1);
  for (GLenum e :
       {GL_PACK_ALIGNMENT, GL_UNPACK_ALIGNMENT, GL_PACK_ROW_LENGTH, GL_UNPACK_ROW_LENGTH,
        GL_PACK_SKIP_ROWS, GL_PACK_SKIP_PIXELS, GL_UNPACK_SKIP_ROWS, GL_UNPACK_SKIP_PIXELS,
        GL_BLEND_SRC_RGB, GL_BLEND_DST_RGB, GL_BLEND_EQUATION_RGB, GL_DEPTH_FUNC, GL_CULL_FACE_MODE,
        GL_FRONT_FACE, GL_STENCIL_FUNC, GL_STENCIL_REF, GL_STENCIL_WRITEMASK}) {
    ints(("enum " + std::to_string(e)).c_str(), e, 1);
  }
  ints("color clear", GL_COLOR_CLEAR_VALUE, 4);
  ints("blend color", GL_BLEND_COLOR, 4);
  ints("depth range", GL_DEPTH_RANGE, 2);
  for (GLenum e : {GL_BLEND_SRC_ALPHA,
                   GL_BLEND_DST_ALPHA,
                   GL_BLEND_EQUATION_ALPHA,
                   GL_STENCIL_FAIL,
                   GL_STENCIL_PASS_DEPTH_FAIL,
                   GL_STENCIL_PASS_DEPTH_PASS,
                   GL_STENCIL_VALUE_MASK,
                   GL_STENCIL_BACK_FUNC,
                   GL_STENCIL_BACK_REF,
                   GL_STENCIL_BACK_VALUE_MASK,
                   GL_STENCIL_BACK_WRITEMASK,
                   GL_STENCIL_BACK_FAIL,
                   GL_STENCIL_BACK_PASS_DEPTH_FAIL,
                   GL_STENCIL_BACK_PASS_DEPTH_PASS,
                   GL_STENCIL_CLEAR_VALUE,
                   GL_DEPTH_WRITEMASK,
                   GL_ELEMENT_ARRAY_BUFFER_BINDING,
                   GL_UNIFORM_BUFFER_BINDING,
                   GL_COPY_READ_BUFFER_BINDING,
                   GL_COPY_WRITE_BUFFER_BINDING,
                   GL_TRANSFORM_FEEDBACK_BINDING,
                   GL_FRAGMENT_SHADER_DERIVATIVE_HINT,
                   GL_READ_BUFFER}) {
    ints(("enum " + std::to_string(e)).c_str(), e, 1);
  }
  {
    GLfloat f[4];
    glGetFloatv(GL_LINE_WIDTH, f);
    glGetFloatv(GL_POLYGON_OFFSET_FACTOR, f + 1);
    glGetFloatv(GL_POLYGON_OFFSET_UNITS, f + 2);
    glGetFloatv(GL_SAMPLE_COVERAGE_VALUE, f + 3);
    for (int i = 0; i < 4; ++i) s["float " + std::to_string(i)] = {static_cast<GLint>(f[i] * 1000)};
    GLfloat depth_clear = 0;
    glGetFloatv(GL_DEPTH_CLEAR_VALUE, &depth_clear);
    s["depth clear"] = {static_cast<GLint>(depth_clear * 1000)};
  }
  GLboolean mask[4];
  glGetBooleanv(GL_COLOR_WRITEMASK, mask);
  s["color mask"] = {mask[0], mask[1], mask[2], mask[3]};
  for (GLenum cap : {GL_BLEND, GL_DEPTH_TEST, GL_STENCIL_TEST, GL_SCISSOR_TEST, GL_CULL_FACE,
                     GL_RASTERIZER_DISCARD, GL_POLYGON_OFFSET_FILL, GL_SAMPLE_ALPHA_TO_COVERAGE,
                     GL_SAMPLE_COVERAGE, GL_DITHER}) {
    s["enabled " + std::to_string(cap)] = {glIsEnabled(cap)};
  }
  GLint active = 0;
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  for (int u = 0; u < 6; ++u) {
    glActiveTexture(GL_TEXTURE0 + u);
    ints(("texture unit " + std::to_string(u)).c_str(), GL_TEXTURE_BINDING_2D, 1);
    ints(("sampler unit " + std::to_string(u)).c_str(), GL_SAMPLER_BINDING, 1);
    ints(("3d unit " + std::to_string(u)).c_str(), GL_TEXTURE_BINDING_3D, 1);
    ints(("cube unit " + std::to_string(u)).c_str(), GL_TEXTURE_BINDING_CUBE_MAP, 1);
    ints(("array unit " + std::to_string(u)).c_str(), GL_TEXTURE_BINDING_2D_ARRAY, 1);
  }
  glActiveTexture(active);
  return s;
}

// An application's state, far from the defaults.
inline void set_application_state() {
  GLuint objects[8];
  glGenTextures(6, objects);
  for (int u = 0; u < 6; ++u) {
    glActiveTexture(GL_TEXTURE0 + u);
    glBindTexture(GL_TEXTURE_2D, objects[u]);
  }
  glActiveTexture(GL_TEXTURE3);
  GLuint samplers[2];
  glGenSamplers(2, samplers);
  glBindSampler(0, samplers[0]);
  glBindSampler(2, samplers[1]);
  GLuint fbos[2];
  glGenFramebuffers(2, fbos);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbos[0]);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbos[1]);
  GLuint buffers[3];
  glGenBuffers(3, buffers);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, buffers[0]);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffers[1]);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[2]);
  GLuint vao, rb;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  // A linked program in use ("#version 300 es" compiles in GL 4.3+ and GLES 3 contexts).
  const char* vs = "#version 300 es\nvoid main() { gl_Position = vec4(0.0); }";
  const char* fs =
      "#version 300 es\nprecision mediump float;\nout vec4 c;\nvoid main() { c = vec4(1.0); }";
  const GLuint program = glCreateProgram();
  for (auto [type, text] : {std::pair{GL_VERTEX_SHADER, vs}, std::pair{GL_FRAGMENT_SHADER, fs}}) {
    const GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    glAttachShader(program, shader);
  }
  glLinkProgram(program);
  glUseProgram(program);
  glViewport(3, 5, 77, 33);
  glScissor(1, 2, 30, 40);
  for (GLenum cap : {GL_BLEND, GL_DEPTH_TEST, GL_STENCIL_TEST, GL_SCISSOR_TEST, GL_CULL_FACE,
                     GL_POLYGON_OFFSET_FILL, GL_SAMPLE_COVERAGE}) {
    glEnable(cap);
  }
  glDisable(GL_DITHER);
  glBlendFunc(GL_ONE, GL_ONE);
  glBlendEquation(GL_FUNC_SUBTRACT);
  glDepthFunc(GL_GREATER);
  glCullFace(GL_FRONT_AND_BACK);
  glFrontFace(GL_CW);
  glStencilFunc(GL_NEVER, 3, 0xff);
  glStencilMask(0x0f);
  glColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_FALSE);
  glClearColor(0.1f, 0.2f, 0.3f, 0.4f);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
  glPixelStorei(GL_PACK_ROW_LENGTH, 13);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 17);
  glPixelStorei(GL_PACK_SKIP_ROWS, 1);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, 2);
  glBlendColor(0.5f, 0.25f, 0.125f, 1.0f);
  glDepthRangef(0.25f, 0.75f);
  glBlendFuncSeparate(GL_ONE, GL_ONE, GL_ZERO, GL_SRC_ALPHA);
  glStencilOpSeparate(GL_BACK, GL_INCR, GL_DECR, GL_INVERT);
  glStencilFuncSeparate(GL_BACK, GL_LESS, 7, 0x3f);
  glClearStencil(5);
  glClearDepthf(0.5f);
  glDepthMask(GL_FALSE);
  glLineWidth(1.0f);
  glPolygonOffset(2.0f, 3.0f);
  glSampleCoverage(0.5f, GL_TRUE);
  glHint(GL_FRAGMENT_SHADER_DERIVATIVE_HINT, GL_NICEST);
  GLuint more[3];
  glGenBuffers(3, more);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, more[0]);
  glBindBuffer(GL_UNIFORM_BUFFER, more[1]);
  glBindBuffer(GL_COPY_READ_BUFFER, more[2]);
  GLuint extra[3];
  glGenTextures(3, extra);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_3D, extra[0]);
  glBindTexture(GL_TEXTURE_CUBE_MAP, extra[1]);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D_ARRAY, extra[2]);
  glActiveTexture(GL_TEXTURE3);
}

// How many single values a snapshot holds.
inline size_t value_count(const Snapshot& s) {
  size_t n = 0;
  for (const auto& [name, v] : s) n += v.size();
  return n;
}

}  // namespace gl_state
