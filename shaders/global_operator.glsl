// The global operator (reference/global_operator.cpp, docs/operator.md §4): Eq. 3, and with
// burn-out Eq. 4, Ld = L (1 + L / white^2) / (1 + L). `inv_white2` is 1 / white^2 (0: no
// burn-out). An L beyond float (a +Inf pixel scaled up by a dim frame) takes the limit 1, as
// in the reference, instead of inf / inf; burn-out is capped at the largest float.
float global_operator(float l, float inv_white2, float largest_finite) {
  if (!finite(l)) return 1.0;
  float burn = inv_white2 > 0.0 ? min(1.0 + l * inv_white2, largest_finite) : 1.0;
  return min(l / (1.0 + l) * burn, largest_finite);
}
