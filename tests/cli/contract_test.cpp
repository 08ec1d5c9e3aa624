// The CLI contract that holds for every command (DESIGN.md): --json everywhere, --version with the
// commit, the global progress flags.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
#include <set>

#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using ::testing::HasSubstr;

// The command names listed by `thrustspace --help`.
std::set<std::string> Commands(const TempDir& dir) {
  const CliResult help = RunIn(dir, "--help");
  EXPECT_EQ(help.exit_code, 0);
  const std::size_t at = help.out.find("Subcommands:");
  EXPECT_NE(at, std::string::npos) << help.out;
  std::set<std::string> names;
  const std::regex line("\\n  ([a-z0-9-]+) ");
  for (std::sregex_iterator it(help.out.begin() + static_cast<long>(at), help.out.end(), line), end;
       it != end; ++it) {
    names.insert((*it)[1]);
  }
  return names;
}

TEST(CliContract, EveryCommandTakesJson) {
  const TempDir dir;
  const std::set<std::string> commands = Commands(dir);
  EXPECT_GE(commands.size(), 14u);
  for (const char* expected : {"info", "ams", "audit", "render", "render-layout", "report", "simulate-6dof"}) {
    EXPECT_TRUE(commands.count(expected)) << expected;
  }
  for (const std::string& command : commands) {
    const CliResult help = RunIn(dir, command + " --help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_THAT(help.out, HasSubstr("--json")) << command;
  }
}

TEST(CliContract, VersionNamesTheCommit) {
  const TempDir dir;
  const CliResult r = RunIn(dir, "--version");
  EXPECT_EQ(r.exit_code, 0);
  // A git checkout gives the 40-digit commit; a tarball says so.
  const std::regex expected(
      "thrustspace [0-9]+\\.[0-9]+\\.[0-9]+ \\(commit ([0-9a-f]{40}(, built from a modified tree)?|"
      "unknown \\(not built from a git checkout\\))\\)\n");
  EXPECT_TRUE(std::regex_match(r.out, expected)) << r.out;
}

TEST(CliContract, ProgressFlagsAreGlobalAndExclusive) {
  const TempDir dir;
  const std::string layout = "'" + LayoutPath("ghobadi2020-config3.json") + "'";
  EXPECT_EQ(RunIn(dir, "info " + layout + " --quiet").exit_code, 0);
  EXPECT_EQ(RunIn(dir, "--quiet info " + layout).exit_code, 0);
  EXPECT_EQ(RunIn(dir, "info " + layout + " --progress").exit_code, 0);
  const CliResult both = RunIn(dir, "info " + layout + " --progress --quiet");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("excludes"));
}

}  // namespace
}  // namespace thrustspace::testing
