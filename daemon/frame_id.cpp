#include "daemon/frame_id.hpp"

#include <cstdio>
#include <ctime>

namespace shadescan {
namespace {

struct UtcParts {
  std::tm tm{};
  long micros = 0;
};

UtcParts utc(std::chrono::system_clock::time_point t) {
  using namespace std::chrono;
  const auto since = duration_cast<microseconds>(t.time_since_epoch());
  auto secs = duration_cast<seconds>(since);
  long micros = static_cast<long>((since - secs).count());
  if (micros < 0) {  // before 1970: keep the fraction positive
    micros += 1'000'000;
    secs -= seconds(1);
  }
  const std::time_t tt = static_cast<std::time_t>(secs.count());
  UtcParts p;
  gmtime_r(&tt, &p.tm);
  p.micros = micros;
  return p;
}

}  // namespace

std::string frame_id(const Frame& frame) {
  const UtcParts p = utc(frame.captured_at);
  char text[96];
  if (!frame.content_key.empty()) {
    std::snprintf(text, sizeof text, "%04d%02d%02dT%02d%02d%02d_%06ld-%.16s", p.tm.tm_year + 1900,
                  p.tm.tm_mon + 1, p.tm.tm_mday, p.tm.tm_hour, p.tm.tm_min, p.tm.tm_sec, p.micros,
                  frame.content_key.c_str());
  } else {
    std::snprintf(text, sizeof text, "%04d%02d%02dT%02d%02d%02d_%06ld-%016llu", p.tm.tm_year + 1900,
                  p.tm.tm_mon + 1, p.tm.tm_mday, p.tm.tm_hour, p.tm.tm_min, p.tm.tm_sec, p.micros,
                  static_cast<unsigned long long>(frame.sequence));
  }
  return text;
}

std::string rfc3339(std::chrono::system_clock::time_point t) {
  const UtcParts p = utc(t);
  char text[64];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%06ldZ", p.tm.tm_year + 1900,
                p.tm.tm_mon + 1, p.tm.tm_mday, p.tm.tm_hour, p.tm.tm_min, p.tm.tm_sec, p.micros);
  return text;
}

}  // namespace shadescan
