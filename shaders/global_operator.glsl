// The global operator (reference/global_operator.cpp, docs/operator.md §4): Eq. 3, and with
// burn-out Eq. 4, Ld = L (1 + L / white^2) / (1 + L). An L beyond float (a +Inf pixel scaled
// up by a dim frame) takes the limit 1, as in the reference, instead of inf / inf; burn-out is
// capped at the largest float. It is (L / W) / W as in the reference: a white below float's
// range (1e-300 arrives as 0) burns out every lit pixel, one above it (1e300 arrives as +Inf)
// none; 1 / W^2 would overflow for W < 1e-19. White = max of a black frame (W = 0, L = 0)
// does not burn, as there.
float global_operator(float l, bool burn_out, float white, float largest_finite) {
  if (!finite(l)) return 1.0;
  float burn = burn_out && l > 0.0 ? min(1.0 + (l / white) / white, largest_finite) : 1.0;
  return min(l / (1.0 + l) * burn, largest_finite);
}
