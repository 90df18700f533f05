#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "operator_files.hpp"
#include "tonemap/reference.hpp"

namespace tonemap::operators {

double finite_luminance(double lw) {
  return std::min(lw, double{std::numeric_limits<float>::max()});
}

FrameStatistics frame_statistics(std::span<const double> luminance, double delta) {
  if (!(std::isfinite(delta) && delta >= 0)) {
    throw ParameterError("delta: must be a finite number >= 0");
  }
  FrameStatistics s;
  s.luminance = luminance;
  if (luminance.empty()) return s;
  CompensatedSum log_sum, sum;
  s.min = std::numeric_limits<double>::infinity();
  s.min_positive = std::numeric_limits<double>::infinity();
  for (double l : luminance) {
    log_sum.add(std::log(delta + l));
    sum.add(l);
    s.min = std::min(s.min, l);
    s.max = std::max(s.max, l);
    if (l > 0) s.min_positive = std::min(s.min_positive, l);
  }
  const double n = static_cast<double>(luminance.size());
  s.log_average = std::exp(log_sum.total() / n);
  s.mean = sum.total() / n;
  if (std::isinf(s.min_positive)) s.min_positive = 0.0;
  return s;
}

std::span<const OperatorInfo> operator_list() {
  static const std::array<OperatorInfo, 6> list = {reinhard02_info(), drago03_info(),
                                                   reinhard05_info(), ward97_info(),
                                                   tumblin99_info(),  pattanaik00_info()};
  return list;
}

const OperatorInfo& operator_info(std::string_view name) {
  std::string names;
  for (const OperatorInfo& info : operator_list()) {
    if (info.name == name) return info;
    names += (names.empty() ? "" : ", ") + std::string(info.name);
  }
  throw ParameterError(quoted(name) + " is not an operator; expected one of " + names);
}

double parameter_value(const OperatorInfo& info, std::string_view key,
                       const OperatorValues& values) {
  for (const OperatorParameter& p : info.parameters) {
    if (p.key != key) continue;
    const auto found = values.find(key);
    const double value = found == values.end() ? p.fallback : found->second;
    const std::string problem = number_problem(value, p.bounds);
    const bool fraction = p.integer && std::isfinite(value) && value != std::floor(value);
    if (!problem.empty() || fraction) {
      throw ParameterError("--" + std::string(key) + ": " + shortest(value) + " is invalid (" +
                           (fraction ? std::string("not an integer") : problem) + "; expected " +
                           (p.integer ? "an integer " : "a number ") + p.bounds.text() + ")");
    }
    return value;
  }
  throw ParameterError("--" + std::string(key) + ": no parameter of " + std::string(info.name));
}

std::unique_ptr<GlobalOperator> make_operator(std::string_view name, const OperatorValues& values,
                                              const ToneMapParams& reinhard) {
  const OperatorInfo& info = operator_info(name);
  for (const auto& [key, value] : values) {
    const bool known = std::any_of(info.parameters.begin(), info.parameters.end(),
                                   [&](const OperatorParameter& p) { return p.key == key; });
    if (!known) {
      throw ParameterError(
          "--" + key + " is not a parameter of " + std::string(name) +
          (info.parameters.empty() ? "" : " (its own begin --" + std::string(name) + "-)"));
    }
  }
  if (name == "reinhard02") {
    reinhard.validate();
    return make_reinhard02(reinhard);
  }
  if (name == "drago03") return make_drago03(values);
  if (name == "reinhard05") return make_reinhard05(values);
  if (name == "ward97") return make_ward97(values);
  if (name == "tumblin99") return make_tumblin99(values);
  return make_pattanaik00(values);
}

}  // namespace tonemap::operators
