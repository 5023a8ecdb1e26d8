#include "eval/report.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "base/error.hpp"
#include "base/files.hpp"

namespace shadescan::eval {
namespace {

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

const EvalRow* find_row(const std::vector<EvalRow>& rows, const std::string& scene,
                        const std::string& mode) {
  for (const auto& r : rows) {
    if (r.scene == scene && r.mode == mode) return &r;
  }
  return nullptr;
}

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
                  const std::vector<std::string>& scenes) {
  double sum = 0;
  for (const auto& s : scenes) {
    const EvalRow* r = find_row(rows, s, mode);
    if (r == nullptr || !std::isfinite(r->agreement.nrmse)) return std::nan("");
    sum += r->agreement.nrmse;
  }
  return scenes.empty() ? std::nan("") : sum / static_cast<double>(scenes.size());
}

std::string markdown_table(const std::vector<EvalRow>& rows) {
  const auto modes = modes_of(rows);
  const auto scenes = scenes_of(rows);
  std::string out = "| scene |";
  std::string rule = "|---|";
  for (const auto& m : modes) {
    out += " " + m + " |";
    rule += "---:|";
  }
  out += "\n" + rule + "\n";
  for (const auto& s : scenes) {
    out += "| " + s + " |";
    for (const auto& m : modes) {
      const EvalRow* r = find_row(rows, s, m);
      if (r == nullptr) {
        out += " |";
      } else if (!r->error.empty()) {
        out += " failed |";
      } else {
        out +=
            " " + fixed(r->agreement.nrmse, 3) + " (" + fixed(r->agreement.correlation, 3) + ") |";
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
    for (const auto& m : modes) line += " " + fixed(mean_nrmse(rows, m, over), 3) + " |";
    return line + "\n";
  };
  if (!analytic.empty()) out += mean_row("**mean, analytic scenes**", analytic);
  out += mean_row("**mean, all scenes**", scenes);
  out += "| ms per frame (mean) |";
  for (const auto& m : modes) {
    double sum = 0;
    int n = 0;
    for (const auto& r : rows) {
      if (r.mode == m && r.error.empty()) {
        sum += r.ms;
        ++n;
      }
    }
    out += " " + (n > 0 ? fixed(sum / n, 1) : std::string("n/a")) + " |";
  }
  return out + "\n";
}

std::string csv_table(const std::vector<EvalRow>& rows) {
  std::string out = "scene,mode,nrmse,correlation,vertices,ms,error\n";
  for (const auto& r : rows) {
    out += csv_field(r.scene) + "," + csv_field(r.mode) + "," + fixed(r.agreement.nrmse, 6) + "," +
           fixed(r.agreement.correlation, 6) + "," + std::to_string(r.vertices) + "," +
           fixed(r.ms, 3) + "," + csv_field(r.error) + "\n";
  }
  return out;
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  write_file_atomic(path, text);
}

}  // namespace shadescan::eval
