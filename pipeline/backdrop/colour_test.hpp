#pragma once
// The backdrop outline's test of one pixel (its 3x3 mean) against the backdrop at its place:
// object where its chromaticity is away from the backdrop's by more than the paper's tint and
// the noise explain, or it is clearly brighter than the backdrop (a white object on grey paper),
// or darker than any shadow (a black object). Inline: it runs on every pixel of every frame.

#include <algorithm>
#include <opencv2/core.hpp>

#include "pipeline/backdrop/backdrop_model.hpp"

namespace shadescan {

// Least chromaticity distance that makes a pixel object, however clean the backdrop measured:
// a backdrop is never one colour to better than this.
inline constexpr float chroma_floor = 0.010f;
// Brighter than the backdrop by this share (plus noise): a white object on grey paper.
inline constexpr float brighter = 0.10f;
// Darker than this share of the backdrop: deeper than a shadow with any ambient light.
inline constexpr float darkest_shadow = 0.12f;
// Darker than this share of the backdrop and of its colour: a shadow, or a patch of the
// backdrop's colour on the object, shaded. Backdrop, except inside a hole that is mostly such.
inline constexpr float uncertain_below = 0.9f;
// A single pixel's chromaticity spreads about this much more than the 3x3 mean's.
inline constexpr float edge_spread = 2.0f;

// test_object: of another colour than the backdrop; test_level: of its colour, but darker than
// any shadow or brighter than the paper (object too); test_dim: of its colour and darker, as a
// shadow is; test_backdrop. Object is test_level and above.
inline constexpr unsigned char test_object = 255, test_level = 192, test_dim = 128,
                               test_backdrop = 0;

// What the chroma floor is a share of. `lit`, the frame's test: the lit backdrop's sum, so that a
// shadow keeps the tolerance the lit paper has (its chromaticity errs by more than the lit
// border shows: 8-bit rounding and JPEG's colour are errors of so many levels). `pixel`: the
// pixel's own sum, the floor as the paper's tint alone, which finds a dark rim of a paint close
// to the paper's colour and, in the dark of a cast shadow, noise too.
enum class ChromaFloor { lit, pixel };

// The test's terms that depend on the backdrop and the tolerance only, worked out once a frame:
// the test runs on every pixel, and a loop over plain floats is one the compiler vectorises.
struct ColourTest {
  ColourTest(const BackdropModel& backdrop, float spread, ChromaFloor floor = ChromaFloor::lit)
      : noise(std::max(1.0f, backdrop.noise)),
        noisy(4 * backdrop.chroma_noise),
        spread(spread),
        floor(floor) {}

  // True when the 3x3 mean (b, g, its B + G + R `sum`) is away from the backdrop's chromaticity
  // (ref_b, ref_g) by more than the paper's tint and the noise explain, `lit` the backdrop's sum
  // there. Written without divisions: |(B, G) / S - ref| > tolerance is
  // |(B, G) - ref S| > tolerance S.
  bool chroma_differs(float b, float g, float sum, float lit, float ref_b, float ref_g) const {
    // The border measured the chromaticity's spread on the lit backdrop; a dimmer pixel's (a
    // shadow's) is noisier in proportion, as the same sensor noise is a larger share of it: the
    // tolerance times S is the lit backdrop's tolerance times the larger of S and the lit sum.
    const float brighter_of = std::max(sum, lit);
    const float scaled =
        spread * std::max(chroma_floor * (floor == ChromaFloor::lit ? brighter_of : sum),
                          noisy * brighter_of);
    const float db = b - ref_b * sum, dg = g - ref_g * sum;
    return db * db + dg * dg > scaled * scaled;
  }

  // The pixel's class: test_object, test_level, test_dim or test_backdrop. (b, g, r) is the 3x3
  // mean, `expected` the backdrop's brightness here (mean of B, G, R), (ref_b, ref_g) its
  // chromaticity here.
  unsigned char operator()(float b, float g, float r, float expected, float ref_b,
                           float ref_g) const {
    const float sum = b + g + r;
    const float lit = 3 * expected;  // the backdrop's sum here
    // "Darker than any shadow" needs a backdrop bright enough to tell a shadow from black: in a
    // frame whose backdrop reads within the noise of black (a lens cap, the lamp off, a
    // camera's black frames at start) every pixel would be object.
    const float darkest = darkest_shadow * lit > 3 * noise ? darkest_shadow * lit : 0.0f;
    const bool differs = chroma_differs(b, g, sum, lit, ref_b, ref_g);
    // Bitwise, not short-circuit: no branch, so that the loop over a row vectorises.
    const bool level = (sum < darkest) | (sum > lit * (1 + brighter) + 9 * noise);
    const bool dim = sum < uncertain_below * lit;
    unsigned char out = dim ? test_dim : test_backdrop;
    out = level ? test_level : out;
    return differs ? test_object : out;
  }

  unsigned char operator()(const cv::Vec3b& p, float expected, const cv::Vec2f& ref) const {
    return (*this)(p[0], p[1], p[2], expected, ref[0], ref[1]);
  }

  float noise;   // the backdrop's brightness noise, at least a grey level
  float noisy;   // the chromaticity tolerance the noise alone gives, a share of the sum
  float spread;  // scales the chromaticity tolerance: 1 for the 3x3 mean the border measured
  ChromaFloor floor;
};

// The backdrop's chromaticity at (row, col): one for the frame, or the reference frame's own.
inline cv::Vec2f backdrop_chroma_at(const BackdropModel& backdrop, int row, int col) {
  return backdrop.chroma_map.empty() ? backdrop.chroma
                                     : backdrop.chroma_map.at<cv::Vec2f>(row, col);
}

}  // namespace shadescan
