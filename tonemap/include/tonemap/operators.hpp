// Global tone-mapping operators as black boxes (Artusi et al. 2003): each reads a frame's world
// luminances (every pixel, or a few thousand samples of them) and becomes a monotone curve from
// world to display luminance. One file per operator in reference/operators/, each from its
// paper, in double precision; docs/operators.md defines them and their parameters.
#pragma once

#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tonemap/params.hpp"
#include "tonemap/text_values.hpp"

namespace tonemap::operators {

// What an operator may read of a frame: the luminances it is given (sanitised, >= 0) and their
// statistics. `log_average` is exp(mean(log(delta + L))), as Eq. 1 of the existing operator.
struct FrameStatistics {
  std::span<const double> luminance;
  double log_average = 1.0;
  double mean = 0.0;
  double min = 0.0;           // smallest L (0 when there is a black one)
  double min_positive = 0.0;  // smallest L > 0; 0 when every L is 0
  double max = 0.0;
};

// The statistics of `luminance` (which must outlive the result); delta as Eq. 1's.
FrameStatistics frame_statistics(std::span<const double> luminance, double delta);

class GlobalOperator {
 public:
  virtual ~GlobalOperator() = default;
  // Reads one frame. dt: seconds since the previous frame, used by operators with an
  // adaptation state (dt <= 0 or NaN leaves it where it is); reset: start adapted to this frame
  // (the first frame of a sequence, a single image).
  virtual void prepare(const FrameStatistics& frame, double dt, bool reset) = 0;
  // Display luminance, 1 = the display's white, of world luminance lw (>= 0, finite or +inf):
  // non-decreasing in lw, 0 at 0, finite and >= 0. Values above 1 are burnt out; the display
  // encoding clips them.
  virtual double display(double lw) const = 0;
};

// One parameter of an operator: hdrtm's option is "--" + key.
struct OperatorParameter {
  std::string_view key;  // "drago03-bias"
  std::string_view doc;
  double fallback;  // the default, with its source in docs/operators.md
  Bounds bounds;
  bool integer = false;
};

struct OperatorInfo {
  std::string_view name;   // "drago03"
  std::string_view paper;  // "Drago et al. 2003, adaptive logarithmic mapping"
  bool time_dependent = false;
  std::span<const OperatorParameter> parameters;
};

// Every operator, reinhard02 first.
std::span<const OperatorInfo> operator_list();
// The operator of that name; throws ParameterError listing the names when there is none.
const OperatorInfo& operator_info(std::string_view name);

// Parameter values by key; a missing key takes its default.
using OperatorValues = std::map<std::string, double, std::less<>>;

// The operator `name` with `values`. reinhard02 reads `reinhard` (key, white: the existing
// global operator's parameters); the others their own keys. Throws ParameterError naming the
// option and the value when a value is out of its range, or a key belongs to no parameter of
// this operator.
std::unique_ptr<GlobalOperator> make_operator(std::string_view name, const OperatorValues& values,
                                              const ToneMapParams& reinhard = {});

// The value of `key` in `values` or its default, checked against its bounds.
double parameter_value(const OperatorInfo& info, std::string_view key,
                       const OperatorValues& values);

}  // namespace tonemap::operators
