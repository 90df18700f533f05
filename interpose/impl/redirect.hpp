// The redirected default framebuffer and the frame: what happens in the program's context
// when it becomes current, at each frame boundary, and when anything fails.
#pragma once

#include <cstdint>
#include <string>

#include "context.hpp"

namespace hdrshim {

// Drains the program's pending GL errors into the record before we make GL calls in its
// context, and takes ours off afterwards, so its glGetError sees exactly its own.
class ErrorStash {
 public:
  explicit ErrorStash(ContextRecord& c);
  ~ErrorStash();
  // Whether our calls since construction raised an error (which is then dropped).
  bool failed();

 private:
  ContextRecord& c_;
};

// An error the program's glGetError is to see, as if its last call had raised it.
void raise_program_error(ContextRecord& c, GLenum error);

// What the context tone-maps with, for the log and the HUD: "reinhard global", "reinhard
// local, 8 zones", or another operator (HDRSHIM_OPERATOR, unless it was refused) with its
// sampling, "drago03, 16384 halton samples".
std::string tone_operator_text(const ContextRecord& c, const Settings& s);

// After the program's context `c` became current on a drawable: redirects a window's default
// framebuffer into ours (creating or resizing it), or leaves a pbuffer, pixmap or no
// drawable alone. `drawable` tells drawables apart (what is said of one is said once).
void on_made_current(ContextRecord& c, bool window, std::uintptr_t drawable);

// The frame boundary: tone-maps the frame into the drawable in the private context and
// presents it there. False when the frame was not presented (the caller then does the real
// swap itself: pass-through).
bool present_frame(ContextRecord& c, bool front_buffer = false);

// A swap of the drawable `c` (this thread's record, may be NULL) has current: present_frame
// when the program's context is redirected and the call is the program's, never throwing.
bool present_if_redirected(ContextRecord* c);

// Switches `c` to pass-through for good: says why once, puts what the frame holds so far into
// the real default framebuffer, and gives the program back the real framebuffer 0.
void fall_back(ContextRecord& c, const std::string& why);

// The program set a viewport of width x height at the origin while drawing to the window: if
// the drawable now has that size (it was resized), ours follows before the frame is drawn.
void follow_viewport(ContextRecord& c, int width, int height);

// Colour clamping, in compatibility contexts (values of GL_CLAMP_*_COLOR, not in glad's
// core header): off while the program draws into its window (ours), so over-bright
// fixed-function lighting reaches the float buffer; the program's own values while it draws
// into its framebuffers, whose results must not change.
constexpr GLenum kClampVertexColor = 0x891A;
constexpr GLenum kClampFragmentColor = 0x891B;
// Sets the real clamping to off, or to the program's values.
void set_clamping(ContextRecord& c, bool off);
// After the program's draw framebuffer may have changed: clamping as it should now be.
void follow_clamping(ContextRecord& c);

// Whether the program is compiling a display list (compatibility contexts): GL calls of ours
// would be compiled into it instead of run.
bool compiling_display_list(ContextRecord& c);

// The program clears its window: the first time in a frame, the drawable is asked its size, so
// that a window resized since the last frame (the program handled the event) gets a float
// framebuffer of the new size before anything is drawn, whatever viewport the program sets.
void follow_drawable_at_clear(ContextRecord& c);

// Loads the real GL entry points of the program's context (current on this thread).
bool load_program_gl(ContextRecord& c);

}  // namespace hdrshim
