// The `vantage` program as a whole: version, usage errors, exit codes.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_runner.hpp"

namespace vantage::cli::testing {
namespace {

using ::testing::HasSubstr;

TEST(Main, VersionIsTheProjectVersion) {
  const TempDir dir("vantage_cli_main");
  const CliResult r = RunVantage({"--version"}, dir);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, std::string("vantage ") + VANTAGE_VERSION + "\n");
}

TEST(Main, UsageErrorsExitTwo) {
  const TempDir dir("vantage_cli_usage");
  CliResult r = RunVantage({}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err + r.out, HasSubstr("subcommand"));
  r = RunVantage({"frobnicate"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  r = RunVantage({"check", "only-one-argument.yaml"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  r = RunVantage({"check", "a.yaml", "b.json", "--k", "0"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  r = RunVantage({"check", "a.yaml", "b.json", "--bogus"}, dir);
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Main, HelpExitsZeroAndListsTheVerbs) {
  const TempDir dir("vantage_cli_help");
  const CliResult r = RunVantage({"--help"}, dir);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("validate"));
  EXPECT_THAT(r.out, HasSubstr("check"));
}

}  // namespace
}  // namespace vantage::cli::testing
