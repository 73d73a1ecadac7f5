// The `vantage` program as a whole: version, usage errors, exit codes.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>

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

// Output that cannot be written (a full disk) is not a success: `validate` to
// /dev/full exits 2 and says so; the same run to a file exits 0.
TEST(Main, UnwritableStdoutExitsNonZero) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const TempDir dir("vantage_cli_full");
  const std::string scene =
      std::string(VANTAGE_SOURCE_DIR) + "/examples/seed-lab/scene.yaml";
  const std::string err = dir / "err.txt";
  const std::string command = ShellQuote(VANTAGE_CLI) + " validate " + ShellQuote(scene) +
                              " >/dev/full 2>" + ShellQuote(err);
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_THAT(ReadFile(err), HasSubstr("vantage: stdout: cannot write the output"));
  EXPECT_EQ(RunVantage({"validate", scene}, dir).exit_code, 0);
}

}  // namespace
}  // namespace vantage::cli::testing
