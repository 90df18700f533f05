// Time-dependent adaptation of the key luminance (Goodnight et al. 2003, section 6).
#pragma once

namespace tonemap {

struct AdaptationParams {
  // Time constants in seconds for adapting to a brighter and to a darker scene; the defaults
  // are Krawczyk et al. 2005's cone (0.1 s) and rod (0.4 s) constants.
  double tau_up = 0.1;
  double tau_down = 0.4;
  // Largest time step taken (Goodnight et al. section 6.2); +inf disables the cap.
  double dt_max = 0.1;

  // Throws ParameterError (a std::invalid_argument) naming the first parameter out of range.
  void validate() const;
};

// The adapted luminance, kept as its logarithm and advanced by the exact solution of
// dL/dt = (L* - L) / tau, so any dt / tau is stable, monotone and never overshoots.
class Adaptation {
 public:
  explicit Adaptation(AdaptationParams params = {});

  // One frame, `dt` seconds after the previous one: the state first advances over those dt
  // towards the previous frame's target (what the viewer was looking at meanwhile), then
  // this frame's target luminance is kept for the next interval; returns the adapted
  // luminance this frame is shown with. Holding each frame's target over the interval it is
  // on screen makes the result independent of the frame rate. The first valid target is
  // adopted at once. A target that is not finite and positive is ignored (the previous one
  // stays); a dt that is not finite and positive does not move the state.
  double update(double target_luminance, double dt);

  // Forgets the state (a camera cut): the next valid target is adopted at once.
  void reset() { initialised_ = false; }

  bool initialised() const { return initialised_; }
  // exp(state); 1.0 before the first valid target.
  double luminance() const;
  double log_luminance() const { return log_state_; }
  const AdaptationParams& params() const { return params_; }

 private:
  AdaptationParams params_;
  bool initialised_ = false;
  double log_state_ = 0.0;
  double log_target_ = 0.0;  // the previous frame's, held over the next interval
};

}  // namespace tonemap
