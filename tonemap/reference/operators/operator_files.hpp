// The operators' own files, seen by the registry (registry.cpp) only.
#pragma once

#include <memory>

#include "tonemap/operators.hpp"

namespace tonemap::operators {

const OperatorInfo& reinhard02_info();
const OperatorInfo& drago03_info();
const OperatorInfo& reinhard05_info();
const OperatorInfo& ward97_info();
const OperatorInfo& tumblin99_info();
const OperatorInfo& pattanaik00_info();

std::unique_ptr<GlobalOperator> make_reinhard02(const ToneMapParams& params);
std::unique_ptr<GlobalOperator> make_drago03(const OperatorValues& values);
std::unique_ptr<GlobalOperator> make_reinhard05(const OperatorValues& values);
std::unique_ptr<GlobalOperator> make_ward97(const OperatorValues& values);
std::unique_ptr<GlobalOperator> make_tumblin99(const OperatorValues& values);
std::unique_ptr<GlobalOperator> make_pattanaik00(const OperatorValues& values);

// Sanitised samples stop at the largest float; an infinite lw is read as that.
double finite_luminance(double lw);

}  // namespace tonemap::operators
