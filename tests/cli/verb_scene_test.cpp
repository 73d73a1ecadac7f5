// `vantage scene init`: the starter scene is valid, plans, and is never written
// over an existing file without --force; bad arguments exit 2 naming the option.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace vantage::cli::testing {
namespace {

TEST(SceneInit, WritesAStarterThatValidatesAndPlans) {
  const TempDir dir("vantage_cli_scene_init");
  const std::string scene = dir / "room.yaml";
  CliResult r = RunVantage(
      {"scene", "init", "--floor", "0,0 4,0 4,3 0,3", "--ceiling", "2.7", "-o", scene},
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string text = ReadFile(scene);
  EXPECT_NE(text.find("shell:"), std::string::npos);
  EXPECT_NE(text.find("from_room:"), std::string::npos);
  EXPECT_NE(text.find("closed: true"), std::string::npos);
  EXPECT_NE(text.find("inward: left"), std::string::npos);  // given counter-clockwise
  EXPECT_NE(text.find("height: 2.6"), std::string::npos);
  EXPECT_NE(text.find("# "), std::string::npos);  // commented

  r = RunVantage({"validate", scene}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  // The ROI: 0.3 m off the walls of a 4 x 3 m room, cell-centred 0.1 m grid:
  // x 0.35 .. 3.65 (34), y 0.35 .. 2.65 (24); z 0.55 .. 1.95 (15).
  EXPECT_NE(r.out.find("12240"), std::string::npos) << r.out;

  const std::string layout = dir / "layout.json";
  r = RunVantage({"plan", scene, "-o", layout, "--json", "--no-progress", "--no-bound",
                  "--no-refine"},
                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["uncovered"], 0) << r.out;
  EXPECT_GE(nlohmann::json::parse(ReadFile(layout))["cameras"].size(), 1u);
}

TEST(SceneInit, ClockwiseFloorFacesRight) {
  const TempDir dir("vantage_cli_scene_init_cw");
  const std::string scene = dir / "cw.yaml";
  const CliResult r = RunVantage(
      {"scene", "init", "--floor", "0,0 0,3 4,3 4,0", "--ceiling", "3", "-o", scene},
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(ReadFile(scene).find("inward: right"), std::string::npos);
  EXPECT_EQ(RunVantage({"validate", scene}, dir).exit_code, 0);
}

TEST(SceneInit, RefusesToOverwriteUnlessForced) {
  const TempDir dir("vantage_cli_scene_init_force");
  const std::string scene = dir / "s.yaml";
  std::ofstream(scene) << "keep me\n";
  const std::vector<std::string> args = {"scene",     "init", "--floor", "0,0 4,0 4,3",
                                         "--ceiling", "2.5",  "-o",      scene};
  CliResult r = RunVantage(args, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(scene), "keep me\n");
  std::vector<std::string> forced = args;
  forced.push_back("--force");
  r = RunVantage(forced, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(ReadFile(scene).find("version: 1"), std::string::npos);
}

TEST(SceneInit, BadArgumentsNameTheOption) {
  const TempDir dir("vantage_cli_scene_init_bad");
  const std::string scene = dir / "s.yaml";
  struct Case {
    std::string floor, ceiling, part;
  };
  for (const Case& c :
       {Case{"0,0 4,4 4,0 0,4", "2.5", "--floor"},  // a bow tie
        Case{"0,0 4,0", "2.5", "at least 3 vertices"},
        Case{"0,0 4,x 4,3", "2.5", "--floor"}, Case{"0,0 4,0 4,3", "0", "--ceiling"},
        Case{"0,0 4,0 4,3", "-2", "--ceiling"}}) {
    const CliResult r = RunVantage(
        {"scene", "init", "--floor", c.floor, "--ceiling", c.ceiling, "-o", scene}, dir);
    EXPECT_EQ(r.exit_code, 2) << c.floor << " " << c.ceiling << r.err;
    EXPECT_NE(r.err.find(c.part), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(scene));
  }
}

}  // namespace
}  // namespace vantage::cli::testing
