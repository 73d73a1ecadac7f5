#pragma once
// Editing scene texts in tests: one replacement at a time, and where a marker
// sits (for the line an error must name). Shared by the scene_io tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace vantage::geometry::testing {

// `text` with the single occurrence of `from` replaced by `to`.
inline std::string Replace(std::string text, const std::string& from,
                           const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "not in the scene: " << from;
  if (at == std::string::npos) return text;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "ambiguous: " << from;
  return text.replace(at, from.size(), to);
}

// 1-based line of the first occurrence of `marker`.
inline int LineOf(const std::string& text, const std::string& marker) {
  const size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << marker;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// A rail and a camera: what a scene needs besides its room and ROI.
inline constexpr const char* kRailAndCamera = R"(rails:
  - id: r1
    vertices: [[0, 0], [6, 0], [6, 3]]
    height: 2.6
    inward: left
camera: {hfov_deg: 60, vfov_deg: 40, depth_min: 0.5, depth_max: 4}
)";

}  // namespace vantage::geometry::testing
