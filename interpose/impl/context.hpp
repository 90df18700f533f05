// What the shim knows of each of the program's contexts, and which one is current on each
// thread. A record lives from the context's creation to its destruction; it is made of parts
// that each have one job: the window system's own state, the program's GL as it believes it
// to be (program_state.hpp), our framebuffer standing in for its window's
// (redirected_framebuffer.hpp), the private context, the frame's timing.
#pragma once

#include <glad/gl.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "hud.hpp"
#include "program_state.hpp"
#include "redirected_framebuffer.hpp"
#include "settings.hpp"
#include "tonemap/gpu.hpp"

namespace hdrshim {

enum class Api { Glx, Egl, OSMesa };

class WindowSystem;

// What a window system keeps of one context (its display, config, current drawables): each
// window system defines its own, makes it when the program creates the context, and is the
// only one to read it.
class WindowSystemState {
 public:
  virtual ~WindowSystemState() = default;
};

// The frame boundary's clock: how many frames, when the last was shown, and the CPU
// wall-clock costs of the boundary (making the private context current and the program's
// again, and the whole boundary: the last two from the frame before).
struct FrameTiming {
  long long frames = 0;
  std::chrono::steady_clock::time_point last_present{};
  double switch_to_private_ms = 0, switch_back_ms = 0, frame_boundary_ms = 0;
};

// This frame's questions to the drawable about its size, asked once a frame each, and what of
// our frame overlaps the drawable.
struct FrameSizeChecks {
  int shown_width = 0, shown_height = 0;
  int viewport_asked_width = -1, viewport_asked_height = -1;
  bool asked_at_clear = false;
};

struct ContextRecord {
  Api api = Api::Glx;
  WindowSystem* system = nullptr;
  std::unique_ptr<WindowSystemState> system_state;  // `system`'s own
  int number = 0;          // 0, 1, 2... in order of creation, for captures and statistics
  void* handle = nullptr;  // the program's context
  FramebufferFormat format;

  // The program's context, through the real entry points.
  GladGLContext app_gl{};
  bool app_gl_loaded = false;
  PFNGLBINDFRAMEBUFFERPROC bind_framebuffer_ext = nullptr;  // EXT_framebuffer_object, if any
  PFNGLDELETEFRAMEBUFFERSPROC delete_framebuffers_ext = nullptr;
  bool gles = false;
  bool compatibility = false;

  // Our side: the private context that runs the pipeline, sharing objects with the program's.
  void* private_context = nullptr;  // the window system's context, made by `system`
  GladGLContext private_gl{};
  std::unique_ptr<tonemap::gpu::Pipeline> pipeline;
  std::uint64_t ramp_generation = 0;      // the program's gamma ramp the pipeline reads through
  std::uint64_t settings_generation = 0;  // the settings the pipeline runs on (live reload)
  InputDecision configured_input;         // the input its parameters are for
  std::unique_ptr<Hud> hud;               // made by the first frame HDRSHIM_HUD shows it on
  bool hud_failed = false;                // it failed once: this context runs without it
  long long hud_frame = -1;               // the last frame it was drawn on
  bool toggled_off = false;               // the toggle key gave the window back (keys.hpp)
  bool pass_through = false;              // after a failure, for good
  // The operator the pipeline runs (HDRSHIM_OPERATOR's, or reinhard after a refusal), for the
  // statistics.
  std::string tone_operator = "reinhard";

  // Whether the program's framebuffer 0 is ours now.
  bool redirected = false;
  std::uintptr_t title_checked_drawable = 0;  // the last drawable whose title match was said
  RedirectedFramebuffer framebuffer;
  ProgramState program;
  FrameTiming timing;
  FrameSizeChecks size_checks;

  // The program destroyed it; while some thread still has it current (GLX and EGL defer the
  // destruction) our side stays, and the last thread to unbind it releases it.
  std::atomic<bool> destroyed{false};
  std::atomic<bool> released{false};
  std::atomic<int> bound_threads{0};  // threads it is current on
};

// How each API makes our private context current on the program's drawable and back, swaps,
// and sizes the drawable. One instance per API; what it keeps of each context is the record's
// `system_state`.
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

  // What a glFinish (`finish`) or glFlush of the program ends: nothing, its frame (OSMesa,
  // which has no swap), or a frame drawn into the window's front buffer if that is where the
  // program draws (the GL hooks tell).
  enum class FlushEnds { Nothing, Frame, FrontBufferFrame };
  virtual FlushEnds flush_ends(bool /*finish*/) const { return FlushEnds::FrontBufferFrame; }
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

// Frees the private side (the pipeline and the private context) without GL calls in the
// program's context: for destruction, and after a failure.
void release_private(ContextRecord& c);
// The program destroys its context: our side of it goes now (no GL call in its context), the
// record once no thread has it current.
void forget_context(void* handle);
// Makes `next` this thread's current record, releasing a destroyed one nothing has current.
void make_current_record(ContextRecord* next);

}  // namespace hdrshim
