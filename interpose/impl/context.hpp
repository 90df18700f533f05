// What the shim knows of each of the program's contexts, and which one is current on each
// thread. A record lives from the context's creation to its destruction.
#pragma once

#include <glad/gl.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "tonemap/gpu.hpp"

namespace hdrshim {

enum class Api { Glx, Egl, OSMesa };

// The program's view of its default framebuffer, as the visual or config describes it.
struct FramebufferFormat {
  bool double_buffered = true;
  int red = 8, green = 8, blue = 8, alpha = 0, depth = 24, stencil = 0, samples = 0;
};

class WindowSystem;

struct ContextRecord {
  Api api = Api::Glx;
  WindowSystem* system = nullptr;
  int number = 0;           // 0, 1, 2... in order of creation, for captures and statistics
  void* handle = nullptr;   // the program's context
  void* display = nullptr;  // Display* or EGLDisplay
  void* config = nullptr;   // GLXFBConfig or EGLConfig; null for glXCreateContext (visual)
  unsigned long visual_id = 0;
  int screen = 0;
  unsigned egl_api = 0;        // EGL_OPENGL_API or EGL_OPENGL_ES_API
  unsigned osmesa_format = 0;  // OSMESA_RGBA, ...
  FramebufferFormat format;

  // What is current: GLX drawables, EGL surfaces, or the OSMesa buffer.
  unsigned long draw = 0, read = 0;
  void* draw_surface = nullptr;
  void* read_surface = nullptr;
  void* buffer = nullptr;
  unsigned buffer_type = 0;
  int buffer_width = 0, buffer_height = 0;
  bool egl_srgb_surface = false;

  // Our side: the private context that runs the pipeline, sharing objects with the program's.
  void* private_context = nullptr;
  void* private_config = nullptr;
  GladGLContext app_gl{};  // the program's context, through the real entry points
  bool app_gl_loaded = false;
  PFNGLBINDFRAMEBUFFERPROC bind_framebuffer_ext = nullptr;  // EXT_framebuffer_object, if any
  PFNGLDELETEFRAMEBUFFERSPROC delete_framebuffers_ext = nullptr;
  bool gles = false;
  bool compatibility = false;
  GladGLContext private_gl{};
  std::unique_ptr<tonemap::gpu::Pipeline> pipeline;
  bool pass_through = false;  // after a failure, for good

  // The redirected default framebuffer, in the program's context.
  bool redirected = false;
  GLuint framebuffer = 0, color = 0, depth_stencil = 0;
  // Multisampled visuals: the program draws into `color_multisample`; `color` is its resolve,
  // made in the private context at each frame (and in the program's for reads of the window).
  int samples = 0;
  GLuint color_multisample = 0, resolve_framebuffer = 0;
  // Made at the first read of the window that needs them, in the program's context: the
  // depth/stencil resolve of a multisampled visual, and (ES) the window's colour as bytes.
  GLuint resolve_depth_stencil = 0;
  int resolve_depth_width = 0, resolve_depth_height = 0;
  GLuint bytes_framebuffer = 0, bytes_color = 0;
  int bytes_width = 0, bytes_height = 0;
  GLenum bytes_format = 0;
  GLuint private_read_framebuffer = 0, private_draw_framebuffer = 0;
  GLuint capture_framebuffer = 0;  // the private context's, for reading `color` back
  int width = 0, height = 0;
  int shown_width = 0, shown_height = 0;  // of this frame: what overlaps the drawable
  int viewport_asked_width = -1, viewport_asked_height = -1;  // this frame's size question
  bool size_asked_at_clear = false;  // this frame's first clear of the window asked its size
  // What the program believes is bound, and its default framebuffer's draw/read buffers.
  GLuint logical_draw = 0, logical_read = 0;
  // The program's framebuffer names a bind has been seen to take: binding them again needs
  // no query of what is bound (glBindFramebuffer is on hot paths). Deleting forgets them.
  std::unordered_set<GLuint> known_framebuffers;
  GLenum draw_buffer = GL_BACK, read_buffer = GL_BACK;
  std::vector<GLenum> pending_errors;  // the program's, drained before our calls
  // Compatibility contexts: the program's colour clamping, which holds while it draws into
  // its own framebuffers; while it draws into ours (its window) clamping is off (`clamp_off`),
  // so over-bright fixed-function lighting reaches the float buffer.
  bool clamp_off = false;
  GLint clamp_vertex = GL_TRUE, clamp_fragment = GL_FIXED_ONLY;
  struct PushedBuffers {  // glPushAttrib: the program's names of its buffers and clamping
    GLbitfield mask;
    GLenum draw_buffer, read_buffer;
    GLint clamp_vertex, clamp_fragment;
    GLint depth;  // GL_ATTRIB_STACK_DEPTH with this entry on the stack
  };
  std::vector<PushedBuffers> attrib_stack;

  bool drawable_checked = false;  // GLX: whether `draw` is a window, asked once per drawable
  unsigned long title_checked_drawable = 0;  // the last drawable whose title match was logged
  bool drawable_is_window = false;

  long long frames = 0;
  // CPU wall-clock costs of the frame boundary: making the private context current and the
  // program's again, and the whole boundary (the last two from the frame before).
  double switch_to_private_ms = 0, switch_back_ms = 0, frame_boundary_ms = 0;
  std::chrono::steady_clock::time_point last_present{};
  // The program destroyed it; while some thread still has it current (GLX and EGL defer the
  // destruction) our side stays, and the last thread to unbind it releases it.
  std::atomic<bool> destroyed{false};
  std::atomic<bool> released{false};
  std::atomic<int> bound_threads{0};  // threads it is current on
};

// How each API makes our private context current on the program's drawable and back, swaps,
// and sizes the drawable.
class WindowSystem {
 public:
  virtual ~WindowSystem() = default;
  virtual const char* name() const = 0;
  virtual bool create_private(ContextRecord& c) = 0;
  virtual bool make_private_current(ContextRecord& c) = 0;
  virtual void make_program_current(ContextRecord& c) = 0;
  virtual void destroy_private(ContextRecord& c) = 0;
  // The current draw drawable's size; false if it cannot be told.
  virtual bool drawable_size(ContextRecord& c, int& width, int& height) = 0;
  // The current draw drawable's window title, where the window system has one.
  virtual std::optional<std::string> window_title(ContextRecord&) { return std::nullopt; }
  // Shows what the private context drew into the drawable (a swap; OSMesa: finish).
  virtual void present(ContextRecord& c) = 0;
  virtual tonemap::gpu::ProcLoader loader() const = 0;
};

// The registry: contexts by handle, under one lock; the current one per thread.
ContextRecord* find_context(void* handle);
ContextRecord& add_context(Api api, void* handle);
void remove_context(ContextRecord* record);  // this record, even if its handle was reused
ContextRecord*& current_context();           // this thread's
// Makes `next` this thread's current record; returns the previous one when the program had
// destroyed it and no thread has it current any more (for the caller to release).
ContextRecord* switch_current(ContextRecord* next);
// True for exactly one caller: the one that releases a destroyed record.
bool claim_release(ContextRecord& record);

}  // namespace hdrshim
