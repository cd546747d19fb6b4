// paraquad — the colours of the pictures: the scaled-Jacobian colour map and the fixed
// colours of draw_region / draw_mesh. A header so that tests can check pixels against the
// very values the renderer uses.
//
// The map is matplotlib's viridis, sampled at 256 levels: perceptually uniform (equal SJ
// steps look like equal colour steps, so no false "bands" of bad quality), readable in
// grey-scale and by colour-blind readers. It runs dark purple (SJ 0) → teal (0.5) →
// yellow (1). SJ ≤ 0 (inverted or non-convex quads, and NaN) is magenta, a colour viridis
// never reaches, so inverted quads cannot be mistaken for merely poor ones.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace paraquad::render_detail {

struct Rgb {
  std::uint8_t r, g, b;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// matplotlib 3.6 viridis at t = i / 255, rounded to 8 bits.
inline constexpr std::array<Rgb, 256> kViridis = {{
    {68, 1, 84},    {68, 2, 86},    {69, 4, 87},    {69, 5, 89},    {70, 7, 90},    {70, 8, 92},
    {70, 10, 93},   {70, 11, 94},   {71, 13, 96},   {71, 14, 97},   {71, 16, 99},   {71, 17, 100},
    {71, 19, 101},  {72, 20, 103},  {72, 22, 104},  {72, 23, 105},  {72, 24, 106},  {72, 26, 108},
    {72, 27, 109},  {72, 28, 110},  {72, 29, 111},  {72, 31, 112},  {72, 32, 113},  {72, 33, 115},
    {72, 35, 116},  {72, 36, 117},  {72, 37, 118},  {72, 38, 119},  {72, 40, 120},  {72, 41, 121},
    {71, 42, 122},  {71, 44, 122},  {71, 45, 123},  {71, 46, 124},  {71, 47, 125},  {70, 48, 126},
    {70, 50, 126},  {70, 51, 127},  {70, 52, 128},  {69, 53, 129},  {69, 55, 129},  {69, 56, 130},
    {68, 57, 131},  {68, 58, 131},  {68, 59, 132},  {67, 61, 132},  {67, 62, 133},  {66, 63, 133},
    {66, 64, 134},  {66, 65, 134},  {65, 66, 135},  {65, 68, 135},  {64, 69, 136},  {64, 70, 136},
    {63, 71, 136},  {63, 72, 137},  {62, 73, 137},  {62, 74, 137},  {62, 76, 138},  {61, 77, 138},
    {61, 78, 138},  {60, 79, 138},  {60, 80, 139},  {59, 81, 139},  {59, 82, 139},  {58, 83, 139},
    {58, 84, 140},  {57, 85, 140},  {57, 86, 140},  {56, 88, 140},  {56, 89, 140},  {55, 90, 140},
    {55, 91, 141},  {54, 92, 141},  {54, 93, 141},  {53, 94, 141},  {53, 95, 141},  {52, 96, 141},
    {52, 97, 141},  {51, 98, 141},  {51, 99, 141},  {50, 100, 142}, {50, 101, 142}, {49, 102, 142},
    {49, 103, 142}, {49, 104, 142}, {48, 105, 142}, {48, 106, 142}, {47, 107, 142}, {47, 108, 142},
    {46, 109, 142}, {46, 110, 142}, {46, 111, 142}, {45, 112, 142}, {45, 113, 142}, {44, 113, 142},
    {44, 114, 142}, {44, 115, 142}, {43, 116, 142}, {43, 117, 142}, {42, 118, 142}, {42, 119, 142},
    {42, 120, 142}, {41, 121, 142}, {41, 122, 142}, {41, 123, 142}, {40, 124, 142}, {40, 125, 142},
    {39, 126, 142}, {39, 127, 142}, {39, 128, 142}, {38, 129, 142}, {38, 130, 142}, {38, 130, 142},
    {37, 131, 142}, {37, 132, 142}, {37, 133, 142}, {36, 134, 142}, {36, 135, 142}, {35, 136, 142},
    {35, 137, 142}, {35, 138, 141}, {34, 139, 141}, {34, 140, 141}, {34, 141, 141}, {33, 142, 141},
    {33, 143, 141}, {33, 144, 141}, {33, 145, 140}, {32, 146, 140}, {32, 146, 140}, {32, 147, 140},
    {31, 148, 140}, {31, 149, 139}, {31, 150, 139}, {31, 151, 139}, {31, 152, 139}, {31, 153, 138},
    {31, 154, 138}, {30, 155, 138}, {30, 156, 137}, {30, 157, 137}, {31, 158, 137}, {31, 159, 136},
    {31, 160, 136}, {31, 161, 136}, {31, 161, 135}, {31, 162, 135}, {32, 163, 134}, {32, 164, 134},
    {33, 165, 133}, {33, 166, 133}, {34, 167, 133}, {34, 168, 132}, {35, 169, 131}, {36, 170, 131},
    {37, 171, 130}, {37, 172, 130}, {38, 173, 129}, {39, 173, 129}, {40, 174, 128}, {41, 175, 127},
    {42, 176, 127}, {44, 177, 126}, {45, 178, 125}, {46, 179, 124}, {47, 180, 124}, {49, 181, 123},
    {50, 182, 122}, {52, 182, 121}, {53, 183, 121}, {55, 184, 120}, {56, 185, 119}, {58, 186, 118},
    {59, 187, 117}, {61, 188, 116}, {63, 188, 115}, {64, 189, 114}, {66, 190, 113}, {68, 191, 112},
    {70, 192, 111}, {72, 193, 110}, {74, 193, 109}, {76, 194, 108}, {78, 195, 107}, {80, 196, 106},
    {82, 197, 105}, {84, 197, 104}, {86, 198, 103}, {88, 199, 101}, {90, 200, 100}, {92, 200, 99},
    {94, 201, 98},  {96, 202, 96},  {99, 203, 95},  {101, 203, 94}, {103, 204, 92}, {105, 205, 91},
    {108, 205, 90}, {110, 206, 88}, {112, 207, 87}, {115, 208, 86}, {117, 208, 84}, {119, 209, 83},
    {122, 209, 81}, {124, 210, 80}, {127, 211, 78}, {129, 211, 77}, {132, 212, 75}, {134, 213, 73},
    {137, 213, 72}, {139, 214, 70}, {142, 214, 69}, {144, 215, 67}, {147, 215, 65}, {149, 216, 64},
    {152, 216, 62}, {155, 217, 60}, {157, 217, 59}, {160, 218, 57}, {162, 218, 55}, {165, 219, 54},
    {168, 219, 52}, {170, 220, 50}, {173, 220, 48}, {176, 221, 47}, {178, 221, 45}, {181, 222, 43},
    {184, 222, 41}, {186, 222, 40}, {189, 223, 38}, {192, 223, 37}, {194, 223, 35}, {197, 224, 33},
    {200, 224, 32}, {202, 225, 31}, {205, 225, 29}, {208, 225, 28}, {210, 226, 27}, {213, 226, 26},
    {216, 226, 25}, {218, 227, 25}, {221, 227, 24}, {223, 227, 24}, {226, 228, 24}, {229, 228, 25},
    {231, 228, 25}, {234, 229, 26}, {236, 229, 27}, {239, 229, 28}, {241, 229, 29}, {244, 230, 30},
    {246, 230, 32}, {248, 230, 33}, {251, 231, 35}, {253, 231, 37},
}};

inline constexpr Rgb kInvertedColour{255, 0, 255};   ///< SJ ≤ 0 (magenta)
inline constexpr Rgb kRegionFill{199, 220, 240};     ///< draw_region's interior (light blue)
inline constexpr Rgb kBackground{255, 255, 255};     ///< everything outside the drawing
inline constexpr Rgb kFewerQuadsColour{0, 90, 255};  ///< singular vertex, valence too low
inline constexpr Rgb kMoreQuadsColour{230, 20, 20};  ///< singular vertex, valence too high

/// The number of colour levels of a quad, kInvertedKey included.
inline constexpr int kSjKeys = 257;
/// Key of an inverted quad; keys 1..256 are viridis levels 0..255.
inline constexpr int kInvertedKey = 0;

/// The quantised colour level of a scaled Jacobian: 0 for SJ ≤ 0 (or NaN), else
/// 1 + round(255 · min(SJ, 1)). Keys order like the SJ values they stand for, so "worst
/// quad in a pixel" is simply the smallest key.
inline int sj_key(double sj) {
  if (!(sj > 0.0)) return kInvertedKey;  // also catches NaN
  return 1 + static_cast<int>(std::lround(std::fmin(sj, 1.0) * 255.0));
}

/// Colour of a key (see sj_key).
inline Rgb key_colour(int key) { return key == kInvertedKey ? kInvertedColour : kViridis[key - 1]; }

/// Colour of a scaled Jacobian, exactly as draw_mesh paints it.
inline Rgb sj_colour(double sj) { return key_colour(sj_key(sj)); }

/// Where h sits on draw_size_field's logarithmic scale: 0 at h_min, 1 at h_max, clamped
/// (0.5 for a uniform field, h_max <= h_min).
inline double size_level(double h, double h_min, double h_max) {
  if (!(h_max > h_min) || !(h_min > 0.0)) return 0.5;
  const double t = std::log(h / h_min) / std::log(h_max / h_min);
  return std::fmin(1.0, std::fmax(0.0, t));
}

/// Colour of a size h, exactly as draw_size_field paints it: viridis over log h between
/// h_min (dark purple) and h_max (yellow); a value that is not a positive finite size is
/// kInvertedColour (magenta).
inline Rgb size_colour(double h, double h_min, double h_max) {
  if (!(h > 0.0) || !std::isfinite(h)) return kInvertedColour;
  return kViridis[static_cast<int>(std::lround(255.0 * size_level(h, h_min, h_max)))];
}

}  // namespace paraquad::render_detail
