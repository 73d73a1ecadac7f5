#pragma once
// Editing scene texts in tests: one replacement at a time, and where a marker
// sits (for the line an error must name); a fresh folder per test for the
// files a scene refers to. Shared by the geometry tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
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

// A fresh, empty folder for the running test: TempDir()/`area`/<suite>_<name>.
inline std::string FreshTestDir(const std::string& area) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / area /
      (std::string(info->test_suite_name()) + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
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
