#pragma once
// OpenCV's k-means draws from the thread-local cv::theRNG(); seeding it for the duration of one
// clustering makes one image always give one clustering without disturbing other users.

#include <cstdint>
#include <opencv2/core.hpp>

namespace shadescan {

class SeededRng {
 public:
  explicit SeededRng(std::uint64_t seed) : saved_(cv::theRNG().state) {
    cv::theRNG().state = seed == 0 ? 0x9e3779b97f4a7c15ull : seed;
  }
  ~SeededRng() { cv::theRNG().state = saved_; }
  SeededRng(const SeededRng&) = delete;
  SeededRng& operator=(const SeededRng&) = delete;

 private:
  std::uint64_t saved_;
};

}  // namespace shadescan
