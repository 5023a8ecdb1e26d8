#include "eval/report.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "base/error.hpp"
#include "base/files.hpp"
#include "eval/scanned.hpp"

namespace shadescan::eval {
namespace {

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

const EvalRow* find_row(const std::vector<EvalRow>& rows, const std::string& scene,
                        const std::string& mode, const std::string& capture) {
  for (const auto& r : rows) {
    if (r.scene == scene && r.mode == mode && r.capture == capture) return &r;
  }
  return nullptr;
}

std::vector<std::string> captures_of(const std::vector<EvalRow>& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) {
    if (std::find(out.begin(), out.end(), r.capture) == out.end()) out.push_back(r.capture);
  }
  return out;
}

struct Column {
  std::string mode;
  std::string capture;
};

// CSV fields are quoted when they hold a separator, a quote or a line break (RFC 4180).
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

const std::vector<std::string>& analytic_scenes() {
  static const std::vector<std::string> names = {"sphere-plate", "lettered-dome", "vase"};
  return names;
}

std::vector<std::string> modes_of(const std::vector<EvalRow>& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) {
    if (std::find(out.begin(), out.end(), r.mode) == out.end()) out.push_back(r.mode);
  }
  return out;
}

std::vector<std::string> scenes_of(const std::vector<EvalRow>& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) {
    if (std::find(out.begin(), out.end(), r.scene) == out.end()) out.push_back(r.scene);
  }
  return out;
}

double mean_nrmse(const std::vector<EvalRow>& rows, const std::string& mode,
                  const std::vector<std::string>& scenes, const std::string& capture) {
  double sum = 0;
  for (const auto& s : scenes) {
    const EvalRow* r = find_row(rows, s, mode, capture);
    if (r == nullptr || !std::isfinite(r->agreement.nrmse)) return std::nan("");
    sum += r->agreement.nrmse;
  }
  return scenes.empty() ? std::nan("") : sum / static_cast<double>(scenes.size());
}

std::string markdown_table(const std::vector<EvalRow>& rows) {
  const auto modes = modes_of(rows);
  const auto scenes = scenes_of(rows);
  const auto captures = captures_of(rows);
  std::vector<Column> columns;
  for (const auto& m : modes)
    for (const auto& c : captures) columns.push_back({m, c});
  std::string out = "| scene |";
  std::string rule = "|---|";
  for (const auto& col : columns) {
    out += " " + col.mode + (captures.size() > 1 ? " " + col.capture : std::string()) + " |";
    rule += "---:|";
  }
  out += "\n" + rule + "\n";
  for (const auto& s : scenes) {
    out += "| " + s + " |";
    for (const auto& col : columns) {
      const EvalRow* r = find_row(rows, s, col.mode, col.capture);
      if (r == nullptr) {
        out += " |";
      } else if (!r->error.empty()) {
        out += " failed |";
      } else {
        out += " " + fixed(r->agreement.nrmse, 3) + " (" + fixed(r->agreement.correlation, 3) +
               ")" + (std::isfinite(r->iou) ? " / " + fixed(r->iou, 3) : std::string()) + " |";
      }
    }
    out += "\n";
  }
  std::vector<std::string> analytic;
  for (const auto& s : analytic_scenes()) {
    if (std::find(scenes.begin(), scenes.end(), s) != scenes.end()) analytic.push_back(s);
  }
  auto mean_row = [&](const std::string& title, const std::vector<std::string>& over) {
    std::string line = "| " + title + " |";
    for (const auto& col : columns)
      line += " " + fixed(mean_nrmse(rows, col.mode, over, col.capture), 3) + " |";
    return line + "\n";
  };
  // The mean over every run of the column that has a value; failed runs are counted apart.
  auto mean_of = [&](const Column& col, auto value) {
    double sum = 0;
    int n = 0;
    for (const auto& r : rows) {
      if (r.mode == col.mode && r.capture == col.capture && r.error.empty() &&
          std::isfinite(value(r))) {
        sum += value(r);
        ++n;
      }
    }
    return n > 0 ? sum / n : std::nan("");
  };
  if (!analytic.empty()) out += mean_row("**mean, analytic scenes**", analytic);
  std::vector<std::string> tuning, held_out;
  for (const auto& s : scenes) {
    if (const ScannedScene* scanned = find_scanned(s))
      (scanned->held_out ? held_out : tuning).push_back(s);
  }
  if (!tuning.empty()) out += mean_row("**mean, scanned (tuning)**", tuning);
  if (!held_out.empty()) out += mean_row("**mean, scanned (held out)**", held_out);
  out += mean_row("**mean, all scenes**", scenes);
  // A row of means per column, left out when no run has the value (a table of failures, the
  // modes that estimate no light).
  auto means_row = [&](const std::string& title, double EvalRow::*field, int digits,
                       bool always = false) {
    const bool any = always || std::any_of(rows.begin(), rows.end(), [&](const EvalRow& r) {
                       return std::isfinite(r.*field);
                     });
    if (!any) return std::string();
    std::string line = "| " + title + " |";
    for (const auto& col : columns)
      line += " " + fixed(mean_of(col, [&](const EvalRow& r) { return r.*field; }), digits) + " |";
    return line + "\n";
  };
  out += means_row("footprint IoU (mean)", &EvalRow::iou, 3);
  out += means_row("lamp error, deg (mean)", &EvalRow::lamp_error_deg, 1);
  return out + means_row("ms per frame (mean)", &EvalRow::ms, 1, true);
}

std::string csv_table(const std::vector<EvalRow>& rows) {
  std::string out = "scene,mode,nrmse,correlation,vertices,ms,error,capture,iou,lamp_error_deg\n";
  for (const auto& r : rows) {
    out += csv_field(r.scene) + "," + csv_field(r.mode) + "," + fixed(r.agreement.nrmse, 6) + "," +
           fixed(r.agreement.correlation, 6) + "," + std::to_string(r.vertices) + "," +
           fixed(r.ms, 3) + "," + csv_field(r.error) + "," + csv_field(r.capture) + "," +
           fixed(r.iou, 6) + "," + fixed(r.lamp_error_deg, 3) + "\n";
  }
  return out;
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  write_file_atomic(path, text);
}

}  // namespace shadescan::eval
