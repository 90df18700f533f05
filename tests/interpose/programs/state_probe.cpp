// State isolation under the shim: a GLX program sets ~200 pieces of GL state far from the
// defaults (bindings, enables, masks, blend, stencil, pixel store, viewport/scissor, program,
// VAO, textures on several units and, in a compatibility context, fixed-function matrices,
// lights, material, fog, texture environment), reads them all back before and after each
// swap, and fails on any difference. A GL error it leaves pending before a swap must still be
// there after it. It alternates between its own framebuffer and the default one at swap
// time, and resizes the window once, so the shim's resize path runs too.
//   state_probe compatibility|core [frames]
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glx.h>
#include <X11/Xlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "glx_window.h"

namespace {

using Snapshot = std::map<std::string, std::vector<double>>;
bool compatibility = true;

void ints(Snapshot& s, const std::string& name, GLenum e, int n) {
  std::vector<GLint> v(n, -12345);
  glGetIntegerv(e, v.data());
  s[name].assign(v.begin(), v.end());
}

void floats(Snapshot& s, const std::string& name, GLenum e, int n) {
  std::vector<GLfloat> v(n, -12345.0f);
  glGetFloatv(e, v.data());
  s[name].assign(v.begin(), v.end());
}

Snapshot snapshot() {
  Snapshot s;
  const struct {
    const char* name;
    GLenum e;
    int n;
  } int_state[] = {
      {"program", GL_CURRENT_PROGRAM, 1},
      {"vao", GL_VERTEX_ARRAY_BINDING, 1},
      {"draw fbo", GL_DRAW_FRAMEBUFFER_BINDING, 1},
      {"read fbo", GL_READ_FRAMEBUFFER_BINDING, 1},
      {"renderbuffer", GL_RENDERBUFFER_BINDING, 1},
      {"active texture", GL_ACTIVE_TEXTURE, 1},
      {"viewport", GL_VIEWPORT, 4},
      {"scissor box", GL_SCISSOR_BOX, 4},
      {"array buffer", GL_ARRAY_BUFFER_BINDING, 1},
      {"element buffer", GL_ELEMENT_ARRAY_BUFFER_BINDING, 1},
      {"pack buffer", GL_PIXEL_PACK_BUFFER_BINDING, 1},
      {"unpack buffer", GL_PIXEL_UNPACK_BUFFER_BINDING, 1},
      {"uniform buffer", GL_UNIFORM_BUFFER_BINDING, 1},
      {"copy read buffer", GL_COPY_READ_BUFFER_BINDING, 1},
      {"copy write buffer", GL_COPY_WRITE_BUFFER_BINDING, 1},
      {"texture buffer", GL_TEXTURE_BUFFER_BINDING, 1},
      {"transform feedback", GL_TRANSFORM_FEEDBACK_BINDING, 1},
      {"sampler", GL_SAMPLER_BINDING, 1},
      {"pack alignment", GL_PACK_ALIGNMENT, 1},
      {"unpack alignment", GL_UNPACK_ALIGNMENT, 1},
      {"pack row length", GL_PACK_ROW_LENGTH, 1},
      {"unpack row length", GL_UNPACK_ROW_LENGTH, 1},
      {"pack skip rows", GL_PACK_SKIP_ROWS, 1},
      {"pack skip pixels", GL_PACK_SKIP_PIXELS, 1},
      {"unpack skip rows", GL_UNPACK_SKIP_ROWS, 1},
      {"unpack skip pixels", GL_UNPACK_SKIP_PIXELS, 1},
      {"unpack image height", GL_UNPACK_IMAGE_HEIGHT, 1},
      {"pack swap bytes", GL_PACK_SWAP_BYTES, 1},
      {"unpack lsb first", GL_UNPACK_LSB_FIRST, 1},
      {"blend src rgb", GL_BLEND_SRC_RGB, 1},
      {"blend dst rgb", GL_BLEND_DST_RGB, 1},
      {"blend src alpha", GL_BLEND_SRC_ALPHA, 1},
      {"blend dst alpha", GL_BLEND_DST_ALPHA, 1},
      {"blend equation rgb", GL_BLEND_EQUATION_RGB, 1},
      {"blend equation alpha", GL_BLEND_EQUATION_ALPHA, 1},
      {"depth func", GL_DEPTH_FUNC, 1},
      {"depth writemask", GL_DEPTH_WRITEMASK, 1},
      {"cull face mode", GL_CULL_FACE_MODE, 1},
      {"front face", GL_FRONT_FACE, 1},
      {"polygon mode", GL_POLYGON_MODE, 2},
      {"stencil func", GL_STENCIL_FUNC, 1},
      {"stencil ref", GL_STENCIL_REF, 1},
      {"stencil value mask", GL_STENCIL_VALUE_MASK, 1},
      {"stencil writemask", GL_STENCIL_WRITEMASK, 1},
      {"stencil fail", GL_STENCIL_FAIL, 1},
      {"stencil zfail", GL_STENCIL_PASS_DEPTH_FAIL, 1},
      {"stencil zpass", GL_STENCIL_PASS_DEPTH_PASS, 1},
      {"stencil back func", GL_STENCIL_BACK_FUNC, 1},
      {"stencil back ref", GL_STENCIL_BACK_REF, 1},
      {"stencil back value mask", GL_STENCIL_BACK_VALUE_MASK, 1},
      {"stencil back writemask", GL_STENCIL_BACK_WRITEMASK, 1},
      {"stencil back fail", GL_STENCIL_BACK_FAIL, 1},
      {"stencil back zfail", GL_STENCIL_BACK_PASS_DEPTH_FAIL, 1},
      {"stencil back zpass", GL_STENCIL_BACK_PASS_DEPTH_PASS, 1},
      {"stencil clear", GL_STENCIL_CLEAR_VALUE, 1},
      {"logic op", GL_LOGIC_OP_MODE, 1},
      {"provoking vertex", GL_PROVOKING_VERTEX, 1},
      {"primitive restart index", GL_PRIMITIVE_RESTART_INDEX, 1},
      {"hint derivative", GL_FRAGMENT_SHADER_DERIVATIVE_HINT, 1},
      {"hint line", GL_LINE_SMOOTH_HINT, 1},
      {"hint polygon", GL_POLYGON_SMOOTH_HINT, 1},
      {"hint compression", GL_TEXTURE_COMPRESSION_HINT, 1},
      {"draw buffer", GL_DRAW_BUFFER, 1},
      {"read buffer", GL_READ_BUFFER, 1},
      {"clip origin", GL_CLIP_ORIGIN, 1},
      {"clip depth mode", GL_CLIP_DEPTH_MODE, 1},
      {"patch vertices", GL_PATCH_VERTICES, 1},
  };
  for (const auto& e : int_state) ints(s, e.name, e.e, e.n);
  const struct {
    const char* name;
    GLenum e;
    int n;
  } float_state[] = {
      {"color clear", GL_COLOR_CLEAR_VALUE, 4},
      {"blend color", GL_BLEND_COLOR, 4},
      {"depth range", GL_DEPTH_RANGE, 2},
      {"depth clear", GL_DEPTH_CLEAR_VALUE, 1},
      {"line width", GL_LINE_WIDTH, 1},
      {"point size", GL_POINT_SIZE, 1},
      {"polygon offset factor", GL_POLYGON_OFFSET_FACTOR, 1},
      {"polygon offset units", GL_POLYGON_OFFSET_UNITS, 1},
      {"sample coverage value", GL_SAMPLE_COVERAGE_VALUE, 1},
      {"min sample shading", GL_MIN_SAMPLE_SHADING_VALUE, 1},
  };
  for (const auto& e : float_state) floats(s, e.name, e.e, e.n);
  GLboolean mask[4];
  glGetBooleanv(GL_COLOR_WRITEMASK, mask);
  s["color mask"] = {double(mask[0]), double(mask[1]), double(mask[2]), double(mask[3])};
  const struct {
    const char* name;
    GLenum cap;
  } caps[] = {
      {"blend", GL_BLEND},
      {"depth test", GL_DEPTH_TEST},
      {"stencil test", GL_STENCIL_TEST},
      {"scissor test", GL_SCISSOR_TEST},
      {"cull face", GL_CULL_FACE},
      {"rasterizer discard", GL_RASTERIZER_DISCARD},
      {"polygon offset fill", GL_POLYGON_OFFSET_FILL},
      {"polygon offset line", GL_POLYGON_OFFSET_LINE},
      {"alpha to coverage", GL_SAMPLE_ALPHA_TO_COVERAGE},
      {"sample coverage", GL_SAMPLE_COVERAGE},
      {"dither", GL_DITHER},
      {"framebuffer srgb", GL_FRAMEBUFFER_SRGB},
      {"color logic op", GL_COLOR_LOGIC_OP},
      {"primitive restart", GL_PRIMITIVE_RESTART},
      {"depth clamp", GL_DEPTH_CLAMP},
      {"multisample", GL_MULTISAMPLE},
      {"line smooth", GL_LINE_SMOOTH},
      {"program point size", GL_PROGRAM_POINT_SIZE},
      {"clip distance 0", GL_CLIP_DISTANCE0},
      {"seamless cube map", GL_TEXTURE_CUBE_MAP_SEAMLESS},
      {"sample shading", GL_SAMPLE_SHADING},
  };
  for (const auto& c : caps) s[std::string("enabled ") + c.name] = {double(glIsEnabled(c.cap))};
  GLint active = 0;
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  for (int u = 0; u < 6; ++u) {
    glActiveTexture(GL_TEXTURE0 + u);
    const std::string unit = " unit " + std::to_string(u);
    ints(s, "texture 2d" + unit, GL_TEXTURE_BINDING_2D, 1);
    ints(s, "texture 3d" + unit, GL_TEXTURE_BINDING_3D, 1);
    ints(s, "texture cube" + unit, GL_TEXTURE_BINDING_CUBE_MAP, 1);
    ints(s, "texture 2d array" + unit, GL_TEXTURE_BINDING_2D_ARRAY, 1);
    ints(s, "texture rectangle" + unit, GL_TEXTURE_BINDING_RECTANGLE, 1);
    ints(s, "sampler" + unit, GL_SAMPLER_BINDING, 1);
    ints(s, "texture 1d" + unit, GL_TEXTURE_BINDING_1D, 1);
    ints(s, "texture 2d multisample" + unit, GL_TEXTURE_BINDING_2D_MULTISAMPLE, 1);
  }
  glActiveTexture(active);
  for (GLuint a = 0; a < 4; ++a) {
    const std::string attribute = "attribute " + std::to_string(a) + " ";
    for (GLenum p : {GL_VERTEX_ATTRIB_ARRAY_ENABLED, GL_VERTEX_ATTRIB_ARRAY_SIZE,
                     GL_VERTEX_ATTRIB_ARRAY_TYPE, GL_VERTEX_ATTRIB_ARRAY_STRIDE}) {
      GLint v = -1;
      glGetVertexAttribiv(a, p, &v);
      s[attribute + std::to_string(p)] = {double(v)};
    }
  }
  if (compatibility) {
    const struct {
      const char* name;
      GLenum e;
      int n;
    } fixed[] = {
        {"modelview matrix", GL_MODELVIEW_MATRIX, 16},
        {"projection matrix", GL_PROJECTION_MATRIX, 16},
        {"texture matrix", GL_TEXTURE_MATRIX, 16},
        {"matrix mode", GL_MATRIX_MODE, 1},
        {"current color", GL_CURRENT_COLOR, 4},
        {"current normal", GL_CURRENT_NORMAL, 3},
        {"current texcoord", GL_CURRENT_TEXTURE_COORDS, 4},
        {"shade model", GL_SHADE_MODEL, 1},
        {"light model ambient", GL_LIGHT_MODEL_AMBIENT, 4},
        {"fog color", GL_FOG_COLOR, 4},
        {"fog density", GL_FOG_DENSITY, 1},
        {"fog mode", GL_FOG_MODE, 1},
        {"alpha test func", GL_ALPHA_TEST_FUNC, 1},
        {"alpha test ref", GL_ALPHA_TEST_REF, 1},
        {"client active texture", GL_CLIENT_ACTIVE_TEXTURE, 1},
        {"accum clear", GL_ACCUM_CLEAR_VALUE, 4},
        {"raster pos", GL_CURRENT_RASTER_POSITION, 4},
        {"zoom x", GL_ZOOM_X, 1},
        {"list base", GL_LIST_BASE, 1},
        {"render mode", GL_RENDER_MODE, 1},
        {"clamp read color", GL_CLAMP_READ_COLOR, 1},
        {"clamp vertex color", GL_CLAMP_VERTEX_COLOR, 1},
        {"clamp fragment color", GL_CLAMP_FRAGMENT_COLOR, 1},
    };
    for (const auto& e : fixed) floats(s, e.name, e.e, e.n);
    GLfloat light[4];
    for (GLenum p : {GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR, GL_POSITION}) {
      glGetLightfv(GL_LIGHT0, p, light);
      s["light0 " + std::to_string(p)].assign(light, light + 4);
    }
    for (GLenum p : {GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR, GL_EMISSION}) {
      glGetMaterialfv(GL_FRONT, p, light);
      s["material " + std::to_string(p)].assign(light, light + 4);
    }
    GLint env = 0;
    glGetTexEnviv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, &env);
    s["texture env mode"] = {double(env)};
    for (GLenum cap : {GL_LIGHTING, GL_LIGHT0, GL_LIGHT1, GL_FOG, GL_ALPHA_TEST, GL_TEXTURE_2D,
                       GL_COLOR_MATERIAL, GL_NORMALIZE, GL_VERTEX_ARRAY, GL_COLOR_ARRAY,
                       GL_NORMAL_ARRAY, GL_TEXTURE_COORD_ARRAY, GL_POINT_SMOOTH, GL_LINE_STIPPLE})
      s["ff enabled " + std::to_string(cap)] = {double(glIsEnabled(cap))};
  }
  return s;
}

// Everything far from its default.
void set_state(GLuint fbo, GLuint read_fbo) {
  GLuint textures[12], samplers[2], buffers[6], vao = 0;
  glGenTextures(12, textures);
  for (int u = 0; u < 6; ++u) {
    glActiveTexture(GL_TEXTURE0 + u);
    glBindTexture(GL_TEXTURE_2D, textures[u]);
    glBindTexture(GL_TEXTURE_CUBE_MAP, textures[6 + u]);
  }
  glActiveTexture(GL_TEXTURE4);
  glGenSamplers(2, samplers);
  glBindSampler(0, samplers[0]);
  glBindSampler(4, samplers[1]);
  glGenBuffers(6, buffers);
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_SHORT, GL_TRUE, 12, nullptr);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, 20, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, buffers[2]);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffers[3]);
  glBindBuffer(GL_UNIFORM_BUFFER, buffers[4]);
  glBindBuffer(GL_COPY_READ_BUFFER, buffers[5]);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, read_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
  glPixelStorei(GL_PACK_ROW_LENGTH, 17);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 19);
  glPixelStorei(GL_PACK_SKIP_ROWS, 3);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, 5);
  glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, 7);
  glViewport(3, 4, 50, 40);
  glScissor(2, 3, 20, 10);
  glEnable(GL_SCISSOR_TEST);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_COLOR, GL_DST_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_CONSTANT_COLOR);
  glBlendEquationSeparate(GL_FUNC_SUBTRACT, GL_MAX);
  glBlendColor(0.1f, 0.2f, 0.3f, 0.4f);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GEQUAL);
  glDepthMask(GL_FALSE);
  glDepthRange(0.2, 0.7);
  glClearDepth(0.25);
  glEnable(GL_STENCIL_TEST);
  glStencilFuncSeparate(GL_FRONT, GL_NOTEQUAL, 3, 0x7f);
  glStencilFuncSeparate(GL_BACK, GL_LESS, 5, 0x3f);
  glStencilOpSeparate(GL_FRONT, GL_INCR, GL_DECR, GL_INVERT);
  glStencilOpSeparate(GL_BACK, GL_REPLACE, GL_INCR_WRAP, GL_DECR_WRAP);
  glStencilMaskSeparate(GL_FRONT, 0x0f);
  glStencilMaskSeparate(GL_BACK, 0xf0);
  glClearStencil(9);
  glColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_FALSE);
  glClearColor(0.3f, 0.6f, 0.9f, 0.5f);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_FRONT);
  glFrontFace(GL_CW);
  glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.5f);
  glLineWidth(1.0f);
  glPointSize(3.0f);
  glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
  glSampleCoverage(0.5f, GL_TRUE);
  glDisable(GL_DITHER);
  glEnable(GL_FRAMEBUFFER_SRGB);
  glEnable(GL_COLOR_LOGIC_OP);
  glLogicOp(GL_XOR);
  glEnable(GL_PRIMITIVE_RESTART);
  glPrimitiveRestartIndex(77);
  glEnable(GL_DEPTH_CLAMP);
  glProvokingVertex(GL_FIRST_VERTEX_CONVENTION);
  glHint(GL_FRAGMENT_SHADER_DERIVATIVE_HINT, GL_NICEST);
  glHint(GL_LINE_SMOOTH_HINT, GL_FASTEST);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glEnable(GL_CLIP_DISTANCE0);
  glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
  glEnable(GL_RASTERIZER_DISCARD);
  glClipControl(GL_UPPER_LEFT, GL_ZERO_TO_ONE);
  glPatchParameteri(GL_PATCH_VERTICES, 4);
  if (compatibility) {
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(-2, 3, -4, 5, -6, 7);
    glMatrixMode(GL_TEXTURE);
    glScalef(2, 3, 4);
    glMatrixMode(GL_MODELVIEW);
    glTranslatef(1, 2, 3);
    glRotatef(30, 0, 1, 0);
    glColor4f(0.1f, 0.2f, 0.3f, 0.4f);
    glNormal3f(0, 0.6f, 0.8f);
    glTexCoord4f(1, 2, 3, 4);
    glShadeModel(GL_FLAT);
    const GLfloat ambient[4] = {0.2f, 0.3f, 0.4f, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    const GLfloat position[4] = {1, 2, 3, 0};
    glLightfv(GL_LIGHT0, GL_POSITION, position);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, ambient);
    glMaterialfv(GL_FRONT, GL_EMISSION, ambient);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_FOG);
    glFogf(GL_FOG_DENSITY, 0.3f);
    glFogi(GL_FOG_MODE, GL_EXP2);
    glFogfv(GL_FOG_COLOR, ambient);
    glEnable(GL_ALPHA_TEST);
    glAlphaFunc(GL_GREATER, 0.25f);
    glEnable(GL_TEXTURE_2D);
    glEnable(GL_COLOR_MATERIAL);
    glEnable(GL_NORMALIZE);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_DECAL);
    glClientActiveTexture(GL_TEXTURE2);
    glEnableClientState(GL_NORMAL_ARRAY);
    glClearAccum(0.1f, 0.2f, 0.3f, 0.4f);
    glRasterPos4f(0.1f, 0.2f, 0.3f, 1.0f);
    glPixelZoom(2.0f, 1.0f);
    glListBase(12);
    glEnable(GL_LINE_STIPPLE);
    glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);
    // Not the defaults: the shim turns both off while the program draws into its window.
    glClampColor(GL_CLAMP_VERTEX_COLOR, GL_FIXED_ONLY);
    glClampColor(GL_CLAMP_FRAGMENT_COLOR, GL_TRUE);
  }
}

int fail(const char* what) {
  std::fprintf(stderr, "state_probe: %s\n", what);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  compatibility = !(argc > 1 && std::strcmp(argv[1], "core") == 0);
  const int frames = argc > 2 ? std::atoi(argv[2]) : 6;
  const int attributes[] = {GLX_DRAWABLE_TYPE,
                            GLX_WINDOW_BIT,
                            GLX_RENDER_TYPE,
                            GLX_RGBA_BIT,
                            GLX_DOUBLEBUFFER,
                            True,
                            GLX_DEPTH_SIZE,
                            24,
                            GLX_STENCIL_SIZE,
                            8,
                            None};
  glx_window window;
  if (!glx_window_open(&window, "state_probe", attributes, 64, 48, nullptr)) return 1;
  Display* d = window.display;
  const Window win = window.window;
  GLXContext ctx = glx_window_context(
      &window, 4, 5,
      compatibility ? GLX_CONTEXT_COMPATIBILITY_PROFILE_BIT_ARB : GLX_CONTEXT_CORE_PROFILE_BIT_ARB);
  if (!ctx || !glXMakeCurrent(d, win, ctx)) return fail("cannot make a 4.5 context current");
  GLuint fbos[2], color[2];
  glGenFramebuffers(2, fbos);
  glGenRenderbuffers(2, color);
  for (int i = 0; i < 2; ++i) {
    glBindRenderbuffer(GL_RENDERBUFFER, color[i]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 32, 32);
    glBindFramebuffer(GL_FRAMEBUFFER, fbos[i]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color[i]);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  size_t pieces = 0;
  for (int f = 0; f < frames; ++f) {
    // Even frames swap with the default framebuffer bound, odd ones with the program's own.
    set_state(f % 2 ? fbos[0] : 0, f % 2 ? fbos[1] : 0);
    if (f == 2) {
      XResizeWindow(d, win, 80, 60);
      XSync(d, False);
    }
    if (glGetError() != GL_NO_ERROR) return fail("setting the state raised an error");
    const Snapshot before = snapshot();
    pieces = before.size();
    glEnable(0x1234);  // a pending error of the program's own, across the swap
    glXSwapBuffers(d, win);
    if (glGetError() != GL_INVALID_ENUM) return fail("the program's pending error was lost");
    if (glGetError() != GL_NO_ERROR) return fail("an error appeared after the swap");
    const Snapshot after = snapshot();
    int differences = 0;
    for (const auto& [name, value] : before) {
      if (after.at(name) != value) {
        std::fprintf(stderr, "state_probe: frame %d: %s changed across the swap\n", f,
                     name.c_str());
        ++differences;
      }
    }
    if (differences) return 1;
    glDisable(GL_RASTERIZER_DISCARD);
    glDisable(GL_SCISSOR_TEST);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  std::printf("state_probe: %zu pieces of state unchanged across %d swaps\n", pieces, frames);
  glXMakeCurrent(d, None, nullptr);
  glXDestroyContext(d, ctx);
  glx_window_close(&window);
  return 0;
}
