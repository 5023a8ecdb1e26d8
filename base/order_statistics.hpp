#pragma once
// Medians of samples (robust levels and spreads: the backdrop's fit, paint albedos, the lamp
// fit's rim rise, a hole's brightness).

#include <algorithm>
#include <cstddef>
#include <vector>

namespace shadescan {

// The element at size/2 in sorted order (the upper median), found by partial reordering of
// `values` in place; `none` when there are no values.
template <class T>
T median_in_place(std::vector<T>& values, T none = T{}) {
  if (values.empty()) return none;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace shadescan
