#include "vantage/layout/layout_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "vantage/errors.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::layout {
namespace {

using geometry::DegToRad;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using vantage::InputError;

// An L-shaped open rail at 2.5 m: (0,0) -> (4,0) -> (4,3), room on the left.
geometry::Scene RailScene() {
  geometry::Scene scene;
  scene.name = "l-room";
  scene.source_path = "l-room.yaml";
  scene.rails.emplace_back(
      "wall", std::vector<Eigen::Vector3d>{{0, 0, 2.5}, {4, 0, 2.5}, {4, 3, 2.5}}, false,
      geometry::InwardSide::kLeft);
  return scene;
}

Layout SampleLayout() {
  const geometry::Scene scene = RailScene();
  Layout layout =
      LayoutFromRailStates(scene, {{"wall", {1.25, DegToRad(20.0), DegToRad(-15.5)}},
                                   {"wall", {4.0, DegToRad(12.0), DegToRad(33.0)}}});
  PlacedCamera free;
  free.id = "ceiling-1";
  free.position = {2.0, 1.5, 2.9};
  free.orientation = {DegToRad(-170.0), DegToRad(75.0), DegToRad(3.0)};
  layout.cameras.push_back(free);
  layout.metadata.method = "pso";
  layout.metadata.seed = 18446744073709551615ull;  // the largest seed survives
  layout.metadata.lower_bound = 3;
  layout.metadata.created_by = "vantage 0.1.0";
  layout.metadata.notes = "line one\nline \"two\"";
  layout.metadata.stats["runtime_s"] = 12.5;
  return layout;
}

// 1-based line of the first occurrence of `needle` (the test's own reference).
int LineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// Runs FromJson and returns the InputError it must throw.
InputError ErrorOf(const std::string& text, const geometry::Scene* scene = nullptr) {
  try {
    FromJson(text, "bad.json", scene);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", 0, "", "");
}

// A valid file, one key per line, to be broken by the tests below.
const char* kGood = R"({
  "format": "vantage-layout",
  "version": 1,
  "scene": "l-room.yaml",
  "cameras": [
    {
      "id": "cam1",
      "position": [1.0, 0.0, 2.5],
      "yaw_deg": 90,
      "pitch_deg": 20
    },
    {
      "id": "cam2",
      "position": [2.0, 0.0, 2.5],
      "yaw_deg": 90,
      "pitch_deg": 20,
      "roll_deg": 0
    }
  ]
}
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(LayoutIo, GoodFileReads) {
  const Layout layout = FromJson(kGood, "good.json");
  ASSERT_EQ(layout.cameras.size(), 2u);
  EXPECT_EQ(layout.scene, "l-room.yaml");
  EXPECT_EQ(layout.cameras[1].id, "cam2");
  EXPECT_DOUBLE_EQ(layout.cameras[1].position.x(), 2.0);
  EXPECT_NEAR(layout.cameras[0].orientation.yaw, geometry::kPi / 2, 1e-15);
  EXPECT_NEAR(layout.cameras[0].orientation.pitch, DegToRad(20.0), 1e-15);
  EXPECT_EQ(layout.cameras[0].orientation.roll, 0.0);  // optional, default 0
  EXPECT_FALSE(layout.cameras[0].rail.has_value());
}

TEST(LayoutIo, RoundTripKeepsEverything) {
  const Layout a = SampleLayout();
  const Layout b = FromJson(ToJson(a), "mem.json");
  EXPECT_EQ(b.version, Layout::kCurrentVersion);
  EXPECT_EQ(b.scene, a.scene);
  ASSERT_EQ(b.cameras.size(), a.cameras.size());
  for (size_t i = 0; i < a.cameras.size(); ++i) {
    SCOPED_TRACE(i);
    const PlacedCamera &ca = a.cameras[i], &cb = b.cameras[i];
    EXPECT_EQ(cb.id, ca.id);
    EXPECT_EQ(cb.position, ca.position);  // metres are written exactly
    EXPECT_NEAR(cb.orientation.yaw, ca.orientation.yaw, 2e-11);
    EXPECT_NEAR(cb.orientation.pitch, ca.orientation.pitch, 2e-11);
    EXPECT_NEAR(cb.orientation.roll, ca.orientation.roll, 2e-11);
    ASSERT_EQ(cb.rail.has_value(), ca.rail.has_value());
    if (ca.rail) {
      EXPECT_EQ(cb.rail->rail_id, ca.rail->rail_id);
      EXPECT_EQ(cb.rail->state.s, ca.rail->state.s);
      EXPECT_NEAR(cb.rail->state.pitch, ca.rail->state.pitch, 2e-11);
      EXPECT_NEAR(cb.rail->state.yaw_offset, ca.rail->state.yaw_offset, 2e-11);
    }
  }
  EXPECT_EQ(b.metadata.method, "pso");
  EXPECT_EQ(b.metadata.seed, a.metadata.seed);
  EXPECT_EQ(b.metadata.lower_bound, 3);
  EXPECT_EQ(b.metadata.created_by, a.metadata.created_by);
  EXPECT_EQ(b.metadata.notes, a.metadata.notes);
  EXPECT_EQ(b.metadata.stats, a.metadata.stats);
  // Degrees are written rounded: 20 deg is "20.0", not 19.999999999999996.
  const std::string text = ToJson(a);
  EXPECT_NE(text.find("\"pitch_deg\": 20.0,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"yaw_offset_deg\": -15.5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\"position\": [2.0, 1.5, 2.9]"), std::string::npos) << text;
  // A second trip gives the same text: nothing drifts.
  EXPECT_EQ(ToJson(b), ToJson(FromJson(ToJson(b), "mem.json")));
}

TEST(LayoutIo, FileRoundTripIsAtomicAndLeavesNoTempFiles) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vantage_layout_io_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "layout.json").string();
  {
    std::ofstream old(path);
    old << "old content";
  }
  const Layout a = SampleLayout();
  SaveLayout(a, path);
  const Layout b = LoadLayout(path, nullptr);
  EXPECT_EQ(b.cameras.size(), a.cameras.size());
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "layout.json");
  }
  EXPECT_EQ(files, 1);
  // A folder that does not exist: an InputError naming the file, nothing created.
  const std::string missing = (dir / "no" / "such" / "layout.json").string();
  try {
    SaveLayout(a, missing);
    ADD_FAILURE() << "SaveLayout into a missing folder succeeded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_THAT(e.what(), HasSubstr("cannot write"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
  std::filesystem::remove_all(dir);
}

TEST(LayoutIo, MissingFileIsAnInputError) {
  try {
    LoadLayout("/nonexistent/layout.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith("/nonexistent/layout.json: "));
  }
  const std::string folder = std::filesystem::temp_directory_path().string();
  try {
    LoadLayout(folder);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), folder + ": is a folder, not a layout file");
  }
}

TEST(LayoutIo, SyntaxErrorHasItsLine) {
  // A missing comma after "yaw_deg": 90 -> the error is at the next key's line.
  const std::string text =
      Replace(kGood, "\"yaw_deg\": 90,\n      \"pitch_deg\": 20\n    },",
              "\"yaw_deg\": 90\n      \"pitch_deg\": 20\n    },");
  const InputError e = ErrorOf(text);
  EXPECT_EQ(e.line(), LineOf(text, "\"pitch_deg\": 20"));
  EXPECT_EQ(e.field(), "JSON");
  EXPECT_THAT(e.what(), StartsWith("bad.json:" + std::to_string(e.line()) + ": JSON: "));
  EXPECT_THAT(e.what(), HasSubstr("column"));
}

// Found by fuzz/layout_fuzz.cpp: a long run of tabs and carriage returns made
// nlohmann's message long enough that std::regex, matching it to find the line,
// overflowed the stack. The line and column come out of the message by hand.
TEST(LayoutIo, LongWhitespaceRunInASyntaxErrorHasItsLine) {
  const std::string text = "{\n  \"cameras\"" + std::string(5000, '\t') + ":" +
                           std::string(3000, '\t') + std::string(2000, '\r') +
                           std::string(3000, '\t');
  const InputError e = ErrorOf(text);
  EXPECT_EQ(e.file(), "bad.json");
  EXPECT_EQ(e.field(), "JSON");
  EXPECT_GE(e.line(), 2);
  EXPECT_NE(e.problem().find("syntax error"), std::string::npos) << e.problem();
  EXPECT_NE(e.problem().find("(column "), std::string::npos) << e.problem();
  // The overflow message keeps its literal and line.
  const InputError big = ErrorOf("{\n  \"version\": 1e999\n}");
  EXPECT_EQ(big.line(), 2);
  EXPECT_EQ(big.problem(), "number out of range (got 1e999)");
}

TEST(LayoutIo, TruncatedFileIsASyntaxError) {
  const std::string text = std::string(kGood).substr(0, 120);
  const InputError e = ErrorOf(text);
  EXPECT_EQ(e.field(), "JSON");
  EXPECT_EQ(e.line(), 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n')));
}

TEST(LayoutIo, NanAndOverflowAreRejectedWithLines) {
  // JSON has no NaN: a syntax error at its line.
  std::string text = Replace(kGood, "\"yaw_deg\": 90,\n      \"pitch_deg\": 20,",
                             "\"yaw_deg\": NaN,\n      \"pitch_deg\": 20,");
  InputError e = ErrorOf(text);
  EXPECT_EQ(e.line(), LineOf(text, "NaN"));
  EXPECT_EQ(e.field(), "JSON");
  // A number that does not fit a double.
  text = Replace(kGood, "[2.0, 0.0, 2.5]", "[2.0, 1e999, 2.5]");
  e = ErrorOf(text);
  EXPECT_EQ(e.line(), LineOf(text, "1e999"));
  EXPECT_THAT(e.problem(), HasSubstr("1e999"));
}

TEST(LayoutIo, MissingFieldNamesItsPath) {
  const std::string text = Replace(
      kGood, "      \"yaw_deg\": 90,\n      \"pitch_deg\": 20,\n      \"roll_deg\"",
      "      \"pitch_deg\": 20,\n      \"roll_deg\"");
  const InputError e = ErrorOf(text);
  EXPECT_EQ(e.field(), "cameras[1].yaw_deg");
  EXPECT_THAT(e.problem(), HasSubstr("missing"));
  // No line of its own: the line of the camera's opening brace.
  const size_t second = text.find("{", text.find("\"cam1\""));
  EXPECT_EQ(e.line(),
            1 + static_cast<int>(std::count(text.begin(), text.begin() + second, '\n')));
  EXPECT_THAT(e.what(), StartsWith("bad.json:" + std::to_string(e.line()) +
                                   ": cameras[1].yaw_deg: missing"));

  const InputError no_cameras = ErrorOf(R"({"version": 1})");
  EXPECT_EQ(no_cameras.field(), "cameras");
  EXPECT_EQ(no_cameras.line(), 1);
}

TEST(LayoutIo, WrongTypesSayWhatTheyGot) {
  std::string text = Replace(kGood, "\"pitch_deg\": 20,\n      \"roll_deg\"",
                             "\"pitch_deg\": \"twenty\",\n      \"roll_deg\"");
  InputError e = ErrorOf(text);
  EXPECT_EQ(e.field(), "cameras[1].pitch_deg");
  EXPECT_EQ(e.line(), LineOf(text, "\"twenty\""));
  EXPECT_EQ(e.problem(), "expected a number (got \"twenty\", a string)");

  text = Replace(kGood, "[2.0, 0.0, 2.5]", "[2.0, 0.0]");
  e = ErrorOf(text);
  EXPECT_EQ(e.field(), "cameras[1].position");
  EXPECT_EQ(e.line(), LineOf(text, "[2.0, 0.0]"));

  text = Replace(kGood, "[2.0, 0.0, 2.5]", "[2.0, null, 2.5]");
  e = ErrorOf(text);
  EXPECT_EQ(e.field(), "cameras[1].position[1]");
  EXPECT_THAT(e.problem(), HasSubstr("null"));

  text = Replace(kGood, "\"id\": \"cam1\"", "\"id\": 7");
  e = ErrorOf(text);
  EXPECT_EQ(e.field(), "cameras[0].id");
  EXPECT_EQ(e.line(), LineOf(text, "\"id\": 7"));

  e = ErrorOf("[1, 2]");
  EXPECT_EQ(e.field(), "");
  EXPECT_THAT(e.problem(), HasSubstr("expected a JSON object"));

  e = ErrorOf(R"({"version": 1, "cameras": {"id": "a"}})");
  EXPECT_EQ(e.field(), "cameras");
}

TEST(LayoutIo, OutOfRangeValuesAreRejected) {
  const std::string text = Replace(kGood, "\"pitch_deg\": 20,\n      \"roll_deg\"",
                                   "\"pitch_deg\": 95,\n      \"roll_deg\"");
  const InputError e = ErrorOf(text);
  EXPECT_EQ(e.field(), "cameras[1].pitch_deg");
  EXPECT_EQ(e.line(), LineOf(text, "95"));
  EXPECT_THAT(e.problem(), HasSubstr("got 95"));
}

// Sizes a drawing or the parser cannot afford are refused with the limit: a
// 100 000-character camera id, 100 000 nested arrays in metadata (whose paths
// alone took 2.9 GB).
TEST(LayoutIo, OverlongIdsAndDeepNestingAreRefused) {
  std::string text =
      Replace(kGood, "\"id\": \"cam2\"", "\"id\": \"" + std::string(100000, 'x') + "\"");
  InputError e = ErrorOf(text);
  EXPECT_EQ(e.field(), "cameras[1].id");
  EXPECT_EQ(e.line(), 13);  // kGood's cam2 id line
  EXPECT_THAT(e.problem(), HasSubstr("longer than 128 characters (got 100000)"));
  text = Replace(kGood, "\"cameras\"",
                 "\"metadata\": {\"stats\":\n" + std::string(100000, '[') +
                     std::string(100000, ']') + "},\n  \"cameras\"");
  e = ErrorOf(text);
  EXPECT_EQ(e.field(), "nesting");
  EXPECT_EQ(e.line(), 6);
  EXPECT_THAT(e.problem(), HasSubstr("deeper than the limit of 64 levels"));
  // Brackets inside strings do not count; 64 levels are fine.
  EXPECT_NO_THROW(FromJson(
      Replace(kGood, "\"l-room.yaml\"", "\"" + std::string(100, '[') + "\""), "ok.json"));
}

TEST(LayoutIo, DuplicateIdsPointAtTheSecond) {
  const std::string text = Replace(kGood, "\"id\": \"cam2\"", "\"id\": \"cam1\"");
  const InputError e = ErrorOf(text);
  EXPECT_EQ(e.field(), "cameras[1].id");
  const size_t second = text.find("\"id\": \"cam1\"", text.find("\"id\": \"cam1\"") + 1);
  EXPECT_EQ(e.line(),
            1 + static_cast<int>(std::count(text.begin(), text.begin() + second, '\n')));
  EXPECT_THAT(e.problem(), HasSubstr("duplicate camera id"));
  EXPECT_THAT(e.problem(), HasSubstr("cameras[0]"));

  const InputError empty = ErrorOf(Replace(kGood, "\"id\": \"cam2\"", "\"id\": \"\""));
  EXPECT_EQ(empty.field(), "cameras[1].id");
}

TEST(LayoutIo, DuplicateAndUnknownKeys) {
  std::string text =
      Replace(kGood, "\"roll_deg\": 0", "\"roll_deg\": 0,\n      \"yaw_deg\": 5");
  InputError e = ErrorOf(text);
  EXPECT_EQ(e.field(), "cameras[1].yaw_deg");
  EXPECT_EQ(e.line(), LineOf(text, "\"yaw_deg\": 5"));
  EXPECT_EQ(e.problem(), "duplicate key");

  text = Replace(kGood, "\"roll_deg\": 0", "\"rol_deg\": 0");
  e = ErrorOf(text);
  EXPECT_EQ(e.field(), "cameras[1].rol_deg");
  EXPECT_EQ(e.line(), LineOf(text, "\"rol_deg\""));
  EXPECT_THAT(e.problem(),
              StartsWith("unknown key (did you mean roll_deg? expected one of:"));
  // No suggestion for a key that is not a near miss.
  e = ErrorOf(Replace(kGood, "\"roll_deg\": 0", "\"colour\": 0"));
  EXPECT_THAT(e.problem(), StartsWith("unknown key (expected one of: id, position"));
}

TEST(LayoutIo, UnsupportedVersionAndFormat) {
  std::string text = Replace(kGood, "\"version\": 1", "\"version\": 2");
  InputError e = ErrorOf(text);
  EXPECT_EQ(e.field(), "version");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.problem(),
            "unsupported layout version (got 2; this build reads version 1)");
  // A future version may have new keys: the version is reported, not the key.
  text = Replace(text, "\"scene\"", "\"future_key\": 1, \"scene\"");
  EXPECT_EQ(ErrorOf(text).field(), "version");

  e = ErrorOf(Replace(kGood, "\"version\": 1", "\"version\": 0"));
  EXPECT_EQ(e.field(), "version");
  e = ErrorOf(Replace(kGood, "\"version\": 1", "\"version\": 1.5"));
  EXPECT_EQ(e.field(), "version");
  EXPECT_THAT(e.problem(), HasSubstr("expected an integer"));
  e = ErrorOf(Replace(kGood, "  \"version\": 1,\n", ""));
  EXPECT_EQ(e.field(), "version");
  EXPECT_THAT(e.problem(), HasSubstr("missing"));

  e = ErrorOf(Replace(kGood, "\"vantage-layout\"", "\"vantage-scene\""));
  EXPECT_EQ(e.field(), "format");
  EXPECT_EQ(e.line(), 2);
  // A wrong format is named before a missing version.
  e = ErrorOf(Replace(Replace(kGood, "  \"version\": 1,\n", ""), "\"vantage-layout\"",
                      "\"other\""));
  EXPECT_EQ(e.field(), "format");
  EXPECT_EQ(e.problem(),
            "not a layout file (got \"other\", a string, expected \"vantage-layout\")");
}

// Neither `format` nor `version`: another tool's JSON, said as such rather
// than "missing required field".
TEST(LayoutIo, NeitherFormatNorVersionIsNotAVantageLayout) {
  const InputError e = ErrorOf(R"({
  "cameras": [{"id": "a", "position": [0, 0, 2]}]
})");
  EXPECT_EQ(e.file(), "bad.json");
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(std::string(e.what()),
            "bad.json:1: not a Vantage layout file: it has neither \"format\": "
            "\"vantage-layout\" nor \"version\"");
}

TEST(LayoutIo, MetadataIsChecked) {
  const std::string base = R"({"version": 1, "cameras": [], "metadata": )";
  EXPECT_EQ(ErrorOf(base + R"({"seed": -1}})").field(), "metadata.seed");
  EXPECT_EQ(ErrorOf(base + R"({"lower_bound": 2.5}})").field(), "metadata.lower_bound");
  EXPECT_EQ(ErrorOf(base + R"({"stats": {"t": "x"}}})").field(), "metadata.stats.t");
  EXPECT_EQ(ErrorOf(base + R"({"author": "me"}})").field(), "metadata.author");
  const Layout ok = FromJson(base + R"({"seed": 7, "stats": {"t": 1.5}}})", "m.json");
  EXPECT_EQ(ok.metadata.seed, 7u);
  EXPECT_EQ(ok.metadata.stats.at("t"), 1.5);
  EXPECT_TRUE(ok.cameras.empty());  // an empty layout is valid
}

TEST(LayoutIo, InvalidInMemoryLayoutsAreNotWritten) {
  Layout layout = SampleLayout();
  EXPECT_EQ(ValidateLayout(layout), "");
  layout.cameras[1].position.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ValidateLayout(layout), HasSubstr("cameras[1]"));
  EXPECT_THROW(ToJson(layout), std::invalid_argument);

  layout = SampleLayout();
  layout.cameras[2].id = layout.cameras[0].id;
  EXPECT_THAT(ValidateLayout(layout), HasSubstr("duplicate"));
  layout = SampleLayout();
  layout.version = 9;
  EXPECT_THAT(ValidateLayout(layout), HasSubstr("version"));
  layout = SampleLayout();
  layout.metadata.stats["bad"] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ValidateLayout(layout), HasSubstr("metadata.stats.bad"));
}

// ---- checks against the scene -------------------------------------------------

std::string RailCameraText(const std::string& rail_id, double s, double x, double y,
                           double yaw_deg) {
  std::ostringstream out;
  out.precision(17);
  out << R"({
  "version": 1,
  "cameras": [
    {
      "id": "r1",
      "position": [)"
      << x << ", " << y << R"(, 2.5],
      "yaw_deg": )"
      << yaw_deg << R"(,
      "pitch_deg": 20,
      "rail": {
        "id": ")"
      << rail_id << R"(",
        "s": )"
      << s << R"(,
        "pitch_deg": 20,
        "yaw_offset_deg": 10
      }
    }
  ]
}
)";
  return out.str();
}

TEST(LayoutIo, ConsistentRailCameraPasses) {
  const geometry::Scene scene = RailScene();
  // s = 1 on the first edge (direction +x, inward left = +y, yaw 90) + 10 deg.
  const std::string text = RailCameraText("wall", 1.0, 1.0, 0.0, 100.0);
  const Layout layout = FromJson(text, "ok.json", &scene);
  EXPECT_NO_THROW(ValidateAgainstScene(layout, scene));
  // Within the 1 mm tolerance (0.9 mm off) still passes.
  EXPECT_NO_THROW(
      FromJson(RailCameraText("wall", 1.0, 1.0009, 0.0, 100.0), "ok", &scene));
}

TEST(LayoutIo, RailChecksAgainstTheScene) {
  const geometry::Scene scene = RailScene();
  // Unknown rail.
  std::string text = RailCameraText("door", 1.0, 1.0, 0.0, 100.0);
  InputError e = ErrorOf(text, &scene);
  EXPECT_EQ(e.field(), "cameras[0].rail.id");
  EXPECT_EQ(e.line(), LineOf(text, "\"door\""));
  EXPECT_THAT(e.problem(), HasSubstr("scene has: wall"));
  // Without a scene the same file is fine.
  EXPECT_NO_THROW(FromJson(text, "x.json"));

  // Position 2 mm off the rail state.
  text = RailCameraText("wall", 1.0, 1.002, 0.0, 100.0);
  e = ErrorOf(text, &scene);
  EXPECT_EQ(e.field(), "cameras[0].position");
  EXPECT_EQ(e.line(), LineOf(text, "\"position\""));
  EXPECT_THAT(e.problem(), HasSubstr("2 mm"));

  // Orientation 1 deg off.
  e = ErrorOf(RailCameraText("wall", 1.0, 1.0, 0.0, 101.0), &scene);
  EXPECT_EQ(e.field(), "cameras[0].yaw_deg");
  EXPECT_THAT(e.problem(), HasSubstr("rail state gives yaw 100"));

  // s beyond the end of an open rail (length 7).
  e = ErrorOf(RailCameraText("wall", 7.5, 4.0, 3.0, 100.0), &scene);
  EXPECT_EQ(e.field(), "cameras[0].rail.s");
  EXPECT_THAT(e.problem(), HasSubstr("got 7.5"));
}

TEST(LayoutIo, ValidateAgainstSceneWithoutLines) {
  const geometry::Scene scene = RailScene();
  Layout layout = SampleLayout();
  EXPECT_NO_THROW(ValidateAgainstScene(layout, scene, "mem"));
  layout.cameras[1].position.z() += 0.01;
  try {
    ValidateAgainstScene(layout, scene, "mem");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.field(), "cameras[1].position");
    EXPECT_THAT(e.what(), StartsWith("mem: cameras[1].position: "));
  }
  layout = SampleLayout();
  layout.cameras[0].rail->rail_id = "nope";
  EXPECT_THROW(ValidateAgainstScene(layout, scene), InputError);
}

// RailScene plus a ceiling over the L at 3 m (world x, y are the surface
// coordinates).
geometry::Scene SurfaceScene() {
  geometry::Scene scene = RailScene();
  scene.surfaces.push_back(geometry::Surface::Ceiling(
      "ceiling", {{0, 0}, {4, 0}, {4, 3}, {0, 3}}, 3.0, 0.0, 0.5));
  return scene;
}

TEST(LayoutIo, SurfaceCamerasRoundTripAndCheckAgainstTheScene) {
  const geometry::Scene scene = SurfaceScene();
  Layout layout = SampleLayout();
  layout.cameras.push_back(MakeSurfaceCamera(
      "top", scene.surfaces[0], {1.5, 2.25, DegToRad(80.0), DegToRad(-30.0)}));
  const std::string text = ToJson(layout);
  EXPECT_THAT(text, HasSubstr("\"surface\": {"));
  const Layout back = FromJson(text, "s.json", &scene);
  ASSERT_EQ(back.cameras.size(), 4u);
  const PlacedCamera& top = back.cameras[3];
  ASSERT_TRUE(top.surface);
  EXPECT_FALSE(top.rail);
  EXPECT_EQ(top.surface->surface_id, "ceiling");
  EXPECT_DOUBLE_EQ(top.surface->state.u, 1.5);
  EXPECT_DOUBLE_EQ(top.surface->state.v, 2.25);
  EXPECT_NEAR(top.surface->state.pitch, DegToRad(80.0), 1e-10);
  EXPECT_NEAR(top.surface->state.yaw_offset, DegToRad(-30.0), 1e-10);
  EXPECT_TRUE(top.position.isApprox(Eigen::Vector3d(1.5, 2.25, 3.0)));
  // Old files (no surface key anywhere) read as before.
  EXPECT_FALSE(FromJson(ToJson(SampleLayout()), "old.json", &scene).cameras[0].surface);
}

TEST(LayoutIo, SurfaceChecks) {
  const geometry::Scene scene = SurfaceScene();
  Layout layout;
  layout.cameras.push_back(
      MakeSurfaceCamera("top", scene.surfaces[0], {1.0, 1.0, DegToRad(90.0), 0.0}));
  const std::string good = ToJson(layout);
  // Unknown surface id (named with the ones the scene has).
  std::string text = good;
  text.replace(text.find("\"ceiling\""), 9, "\"roof\"");
  InputError e = ErrorOf(text, &scene);
  EXPECT_EQ(e.field(), "cameras[0].surface.id");
  EXPECT_THAT(e.problem(), HasSubstr("scene has: ceiling"));
  EXPECT_NO_THROW(FromJson(text, "x.json"));  // no scene: not checked
  // Off the polygon.
  Layout off = layout;
  off.cameras[0].surface->state.u = 5.0;
  off.cameras[0].position.x() = 5.0;
  e = ErrorOf(ToJson(off), &scene);
  EXPECT_EQ(e.field(), "cameras[0].surface.u");
  EXPECT_THAT(e.problem(), HasSubstr("outside the surface"));
  // Position that does not match the surface state.
  Layout moved = layout;
  moved.cameras[0].position.z() = 2.9;
  e = ErrorOf(ToJson(moved), &scene);
  EXPECT_EQ(e.field(), "cameras[0].position");
  EXPECT_THAT(e.problem(), HasSubstr("surface state"));
  // Rail and surface together, a missing field, an unknown key.
  text = good;
  text.replace(text.find("\"surface\""), 9,
               "\"rail\": {\"id\": \"wall\", \"s\": 1, \"pitch_deg\": 10, "
               "\"yaw_offset_deg\": 0}, \"surface\"");
  e = ErrorOf(text, nullptr);
  EXPECT_EQ(e.field(), "cameras[0].surface");
  EXPECT_THAT(e.problem(), HasSubstr("not both"));
  text = good;
  text.replace(text.find("\"u\""), 3, "\"w\"");
  e = ErrorOf(text, nullptr);
  EXPECT_EQ(e.field(), "cameras[0].surface.w");
}

TEST(LayoutIo, OutOfBoundsNamesTheCameraAndTheMount) {
  geometry::Scene scene = SurfaceScene();
  geometry::StateBounds wall = scene.bounds;
  wall.pitch_max = DegToRad(15.0);
  scene.rail_bounds = {wall};
  geometry::StateBounds ceiling = scene.bounds;
  ceiling.pitch_min = DegToRad(60.0);
  ceiling.pitch_max = DegToRad(90.0);
  scene.surface_bounds = {ceiling};
  Layout layout = SampleLayout();  // rail pitches 20 (out) and 12 (in)
  layout.cameras.push_back(
      MakeSurfaceCamera("top", scene.surfaces[0], {1.0, 1.0, DegToRad(50.0), 0.0}));
  const std::vector<std::string> out = OutOfBounds(layout, scene);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_THAT(out[0], StartsWith("cam1: pitch 20 deg outside rail \"wall\"'s [10, 15]"));
  EXPECT_THAT(out[1],
              StartsWith("top: pitch 50 deg outside surface \"ceiling\"'s [60, 90]"));
  layout.cameras.pop_back();
  layout.cameras.erase(layout.cameras.begin());
  EXPECT_TRUE(OutOfBounds(layout, scene).empty());
}

}  // namespace
}  // namespace vantage::layout
