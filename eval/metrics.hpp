#pragma once
// How close a model's depths are to the truth, up to the affine map shading cannot fix.

#include <cstddef>
#include <vector>

namespace shadescan::eval {

struct Agreement {
  // RMSE of a * model + b against truth, with (a, b) the least-squares fit, over the range of the
  // truth at those points. 0 = exact up to scale and offset; 1 = errors as large as the depth.
  double nrmse = 0;
  double correlation = 0;  // Pearson's r of model and truth: 1 = same shape, <= 0 = none
  std::size_t points = 0;
};

// model and truth are paired per vertex. Throws Error(usage) when the sizes differ or there are
// fewer than 3 points; a flat truth (no range) or a constant model gives NaN for what it makes
// undefined (nrmse, correlation) rather than a number that looks like a result.
Agreement agreement(const std::vector<double>& model, const std::vector<double>& truth);

}  // namespace shadescan::eval
