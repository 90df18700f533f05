// Pattanaik, Tumblin, Yee & Greenberg 2000, "Time-dependent visual adaptation for fast realistic
// image display": Hunt's cone and rod responses R = I^n / (I^n + sigma^n) (n = 0.73) with their
// half-saturations sigma(A) at the adaptation luminances A, the pigment bleaching B, the
// appearance model (scene white 5 A, black A / 6.4) and the inverse display model (display
// adapted to 25 cd/m2), on luminance. Time: A follows the frame's log-average G with the
// neural time constants t0 (80 ms cones, 150 ms rods), B its steady state with the bleaching
// ODE dB/dt = (1 - B) / tau - G B / k (tau 110 s / 400 s, k 2.2e8 / 16 cd/m2 s), both solved
// exactly for G held over the step, so any dt is stable (the constants as pfstmo has them).
#include <algorithm>
#include <array>
#include <cmath>

#include "operator_files.hpp"

namespace tonemap::operators {

namespace {

const std::array<OperatorParameter, 1> kParameters = {{
    {"pattanaik00-scale", "cd/m2 of one unit of the input (its luminance calibration)", 1.0,
     Bounds{0.0, 1e30, true, false}},
}};

constexpr double kN = 0.73;
constexpr double kWhiteFactor = 5.0;
constexpr double kDarkFactor = 32.0 / 5.0;
constexpr double kDisplayAdaptation = 25.0;  // cd/m2

double cone_sigma(double a) {
  const double k4 = std::pow(1.0 / (5.0 * a + 1.0), 4);
  return 12.9223 * a / (k4 * a + 0.171 * std::pow(1.0 - k4, 2) * std::cbrt(a));
}
double rod_sigma(double a) {
  const double j2 = std::pow(1.0 / (5e4 * a + 1.0), 2);
  return 2.5874 * a / (19000.0 * j2 * a + 0.2615 * std::pow(1.0 - j2, 4) * std::pow(a, 1.0 / 6.0));
}
double response(double i, double sigma) {
  const double in = std::pow(i, kN);
  return in / (in + std::pow(sigma, kN));
}
double cone_bleaching(double a) {
  return 2e6 / (2e6 + a);
}
double rod_bleaching(double a) {
  return 0.04 / (0.04 + a);
}
// The exact step of dB/dt = (1 - B) / tau - G B / k over dt.
double bleaching_step(double b, double g, double dt, double tau, double k) {
  const double rate = 1.0 / tau + g / k;
  const double steady = (1.0 / tau) / rate;
  return steady + (b - steady) * std::exp(-rate * dt);
}

class Pattanaik00 final : public GlobalOperator {
 public:
  explicit Pattanaik00(double scale) : scale_(scale) {
    display_sigma_ = cone_sigma(kDisplayAdaptation);
    display_white_ = kDisplayAdaptation * kWhiteFactor;
    white_display_ = response(display_white_, display_sigma_);
    black_display_ = response(kDisplayAdaptation / kDarkFactor, display_sigma_);
  }

  void prepare(const FrameStatistics& frame, double dt, bool reset) override {
    // A black frame's G = 0 has no half-saturation (0 / 0); the darkest adaptation kept is
    // 1e-9 cd/m2, far below the rods' range, so that no NaN enters the state.
    const double g = std::clamp(scale_ * frame.log_average, 1e-9, 1e30);
    if (reset || !started_) {
      cone_ = rod_ = g;
      cone_b_ = cone_bleaching(g);
      rod_b_ = rod_bleaching(g);
      started_ = true;
    } else if (dt > 0) {  // dt <= 0 or NaN: the state stays
      cone_ += -std::expm1(-dt / 0.080) * (g - cone_);
      rod_ += -std::expm1(-dt / 0.150) * (g - rod_);
      cone_b_ = bleaching_step(cone_b_, g, dt, 110.0, 2.2e8);
      rod_b_ = bleaching_step(rod_b_, g, dt, 400.0, 16.0);
    }
    cone_sigma_ = cone_sigma(cone_);
    rod_sigma_ = rod_sigma(rod_);
    const double white_scene = cone_b_ * response(cone_ * kWhiteFactor, cone_sigma_) +
                               rod_b_ * response(rod_ * kWhiteFactor, rod_sigma_);
    const double black_scene = cone_b_ * response(cone_ / kDarkFactor, cone_sigma_) +
                               rod_b_ * response(rod_ / kDarkFactor, rod_sigma_);
    // The appearance model: the scene's response range mapped onto the display's, compressed
    // only when it is wider, anchored at white (or at black when white fits).
    shift_from_ = 0.0;
    slope_ = 1.0;
    shift_to_ = 0.0;
    const double ratio = (white_display_ - black_display_) / (white_scene - black_scene);
    if (ratio != 1.0 && std::isfinite(ratio)) {
      bool anchored = true;
      if (white_scene > white_display_) {
        shift_from_ = white_scene;
        shift_to_ = white_display_;
      } else if (black_scene < black_display_) {
        shift_from_ = black_scene;
        shift_to_ = black_display_;
      } else {
        anchored = false;
      }
      if (ratio < 1.0 && anchored) slope_ = ratio;
    }
  }

  double display(double lw) const override {
    if (!(lw > 0)) return 0.0;
    const double l = scale_ * finite_luminance(lw);
    const double r = cone_b_ * response(l, cone_sigma_) + rod_b_ * response(l, rod_sigma_);
    const double ra = std::clamp((r - shift_from_) * slope_ + shift_to_, 0.0, 0.9999999);
    // The inverse display model, in units of the display's white; the display shows [0, 1].
    const double i = display_sigma_ * std::pow(ra / (1.0 - ra), 1.0 / kN) / display_white_;
    return std::min(i, 1.0);
  }

 private:
  double scale_;
  double display_sigma_, display_white_, white_display_, black_display_;
  bool started_ = false;
  double cone_ = 1.0, rod_ = 1.0, cone_b_ = 1.0, rod_b_ = 1.0;
  double cone_sigma_ = 1.0, rod_sigma_ = 1.0;
  double shift_from_ = 0.0, slope_ = 1.0, shift_to_ = 0.0;
};

}  // namespace

const OperatorInfo& pattanaik00_info() {
  static const OperatorInfo info{
      "pattanaik00", "Pattanaik et al. 2000, time-dependent visual adaptation", true, kParameters};
  return info;
}

std::unique_ptr<GlobalOperator> make_pattanaik00(const OperatorValues& values) {
  return std::make_unique<Pattanaik00>(
      parameter_value(pattanaik00_info(), "pattanaik00-scale", values));
}

}  // namespace tonemap::operators
