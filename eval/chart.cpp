#include "eval/chart.hpp"

#include <utility>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "eval/report.hpp"

namespace shadescan::eval {
namespace {

// Distinct under colour-blindness (Okabe & Ito), BGR.
const cv::Scalar kPalette[] = {{0, 159, 230}, {233, 180, 86}, {115, 158, 0},   {66, 228, 240},
                               {178, 114, 0}, {0, 94, 213},   {167, 121, 204}, {0, 0, 0}};

// 0.05, 0.1, 0.2, 0.25, 0.5, 1 ...: the smallest round step giving at most about 6 grid lines.
double grid_step(double top) {
  double step = 1e-3;
  for (int i = 0; step * 6 < top && i < 40; ++i) step *= (i % 3 == 1) ? 2.5 : 2;
  return step;
}

}  // namespace

cv::Mat bar_chart(const std::vector<EvalRow>& rows) {
  const auto modes = modes_of(rows);
  // A group of bars per scene and capture, in first-seen order: clean and kiosk side by side.
  std::vector<std::pair<std::string, std::string>> scenes;
  for (const auto& r : rows) {
    const std::pair<std::string, std::string> key{r.scene, r.capture};
    if (std::find(scenes.begin(), scenes.end(), key) == scenes.end()) scenes.push_back(key);
  }
  const int group_w = std::max(20, 24 * static_cast<int>(modes.size()) + 30);
  const int left = 70, right = 190, top = 40, bottom = 70;
  const int plot_w = group_w * std::max<int>(1, static_cast<int>(scenes.size()));
  const int plot_h = 360;
  cv::Mat img(top + plot_h + bottom, left + plot_w + right, CV_8UC3, cv::Scalar(255, 255, 255));

  double highest = 0;
  for (const auto& r : rows) {
    if (std::isfinite(r.agreement.nrmse)) highest = std::max(highest, r.agreement.nrmse);
  }
  const double step = grid_step(std::max(highest, 0.01));
  const double y_max = step * std::ceil(std::max(highest, 0.01) / step);
  auto y_of = [&](double v) {
    return top + plot_h - static_cast<int>(std::lround(v / y_max * plot_h));
  };

  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  for (double v = 0; v <= y_max + 1e-9; v += step) {
    const int y = y_of(v);
    cv::line(img, {left, y}, {left + plot_w, y}, cv::Scalar(220, 220, 220), 1);
    char label[32];
    std::snprintf(label, sizeof label, "%.3g", v);
    cv::putText(img, label, {8, y + 4}, font, 0.4, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  cv::putText(img, "NRMSE (lower is better)", {left, 24}, font, 0.55, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);

  const int bar_w = 22;
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    const int x0 = left + static_cast<int>(s) * group_w + 15;
    for (std::size_t m = 0; m < modes.size(); ++m) {
      const int x = x0 + static_cast<int>(m) * (bar_w + 2);
      const auto it = std::find_if(rows.begin(), rows.end(), [&](const EvalRow& r) {
        return r.scene == scenes[s].first && r.capture == scenes[s].second && r.mode == modes[m];
      });
      if (it == rows.end()) continue;
      if (!std::isfinite(it->agreement.nrmse)) {
        cv::putText(img, "x", {x + 6, top + plot_h - 4}, font, 0.5, cv::Scalar(0, 0, 200), 1,
                    cv::LINE_AA);
        continue;
      }
      cv::rectangle(img, cv::Point(x, y_of(it->agreement.nrmse)),
                    cv::Point(x + bar_w - 1, top + plot_h), kPalette[m % std::size(kPalette)],
                    cv::FILLED);
    }
    int baseline = 0;
    const cv::Size text = cv::getTextSize(scenes[s].first, font, 0.45, 1, &baseline);
    cv::putText(img, scenes[s].first, {x0 + (group_w - 30 - text.width) / 2, top + plot_h + 22},
                font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    if (scenes[s].second != "clean") {
      const cv::Size under = cv::getTextSize(scenes[s].second, font, 0.4, 1, &baseline);
      cv::putText(img, scenes[s].second, {x0 + (group_w - 30 - under.width) / 2, top + plot_h + 40},
                  font, 0.4, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
    }
  }
  cv::line(img, {left, top + plot_h}, {left + plot_w, top + plot_h}, cv::Scalar(0, 0, 0), 1);
  cv::line(img, {left, top}, {left, top + plot_h}, cv::Scalar(0, 0, 0), 1);

  for (std::size_t m = 0; m < modes.size(); ++m) {
    const int y = top + 10 + static_cast<int>(m) * 24;
    const int x = left + plot_w + 20;
    cv::rectangle(img, cv::Point(x, y), cv::Point(x + 16, y + 16),
                  kPalette[m % std::size(kPalette)], cv::FILLED);
    cv::putText(img, modes[m], {x + 24, y + 13}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace shadescan::eval
