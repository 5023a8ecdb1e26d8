#include "eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "base/error.hpp"

namespace shadescan::eval {

Agreement agreement(const std::vector<double>& model, const std::vector<double>& truth) {
  if (model.size() != truth.size()) {
    throw Error(ErrorKind::usage, "agreement: " + std::to_string(model.size()) +
                                      " model depths for " + std::to_string(truth.size()) +
                                      " true depths");
  }
  if (model.size() < 3) throw Error(ErrorKind::usage, "agreement: fewer than 3 points");
  const double n = static_cast<double>(model.size());
  const double mx = std::accumulate(model.begin(), model.end(), 0.0) / n;
  const double my = std::accumulate(truth.begin(), truth.end(), 0.0) / n;
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    const double dx = model[i] - mx, dy = truth[i] - my;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Agreement out;
  out.points = model.size();
  // A constant model is fitted by its offset alone: its error is the truth's spread.
  const double a = sxx > 0 ? sxy / sxx : 0;
  const double b = my - a * mx;
  double residual = 0;  // summed, not syy - a sxy, which cancels to noise for a close fit
  for (std::size_t i = 0; i < model.size(); ++i) {
    const double e = a * model[i] + b - truth[i];
    residual += e * e;
  }
  const auto [lo, hi] = std::minmax_element(truth.begin(), truth.end());
  const double range = *hi - *lo;
  out.nrmse = range > 0 ? std::sqrt(residual / n) / range : kNaN;
  out.correlation = sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : kNaN;
  return out;
}

}  // namespace shadescan::eval
