// The CLI contract that holds for every command (DESIGN.md): --json everywhere, --version with the
// commit, the global progress flags; one vocabulary (issue 17): shared flags with one help text,
// --strict wherever a verdict is printed, one required-sphere rule.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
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
  for (const char* expected :
       {"info", "ams", "audit", "render", "render-layout", "report", "simulate-6dof"}) {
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

// The help entry of `flag` in `command --help`: everything from the flag to the next option,
// whitespace collapsed (CLI11 puts a long text on the line after the value type).
std::string HelpOf(const TempDir& dir, const std::string& command, const std::string& flag) {
  const CliResult help = RunIn(dir, command + " --help");
  const std::size_t at = help.out.find("\n  " + flag);
  if (at == std::string::npos) return "";
  std::size_t end = help.out.find("\n  -", at + 1);
  const std::size_t blank = help.out.find("\n\n", at + 1);
  if (blank < end) end = blank;
  std::string entry =
      help.out.substr(at + 3, end == std::string::npos ? std::string::npos : end - at - 3);
  entry = std::regex_replace(entry, std::regex("\\s+"), " ");
  return entry;
}

TEST(CliContract, SharedFlagsHaveOneHelpText) {
  const TempDir dir;
  const std::map<std::string, std::vector<std::string>> shared = {
      {"--fail", {"ams", "redundancy", "alloc", "compare"}},
      {"--space", {"ams", "redundancy", "compare", "audit", "reliability"}},
      {"--sphere", {"ams", "audit", "compare", "render"}},
      {"--threads", {"audit", "optimize", "simulate-6dof"}},
  };
  for (const auto& [flag, commands] : shared) {
    const std::string first = HelpOf(dir, commands[0], flag);
    EXPECT_FALSE(first.empty()) << commands[0] << " " << flag;
    for (const std::string& command : commands) {
      const std::string text = HelpOf(dir, command, flag);
      // --threads names its work; the rest of the text is the same.
      if (flag == "--threads") {
        EXPECT_THAT(text, HasSubstr("(default 0: one per core)")) << command;
      } else {
        EXPECT_EQ(text, first) << command << " " << flag;
      }
    }
  }
  EXPECT_THAT(HelpOf(dir, "ams", "--sphere"), HasSubstr("0: none"));
}

TEST(CliContract, EveryCommandThatPrintsAVerdictTakesStrict) {
  const TempDir dir;
  for (const char* command :
       {"ams", "redundancy", "reliability", "audit", "simulate", "simulate-6dof", "report"}) {
    EXPECT_FALSE(HelpOf(dir, command, "--strict").empty()) << command;
  }
}

// config3 with its mission changed.
std::string Config3With(const TempDir& dir, const std::string& name,
                        const nlohmann::json& mission) {
  std::ifstream in(LayoutPath("ghobadi2020-config3.json"));
  nlohmann::json layout = nlohmann::json::parse(in);
  for (const auto& [key, value] : mission.items()) layout["mission"][key] = value;
  return dir.Write(name, layout.dump(2));
}

TEST(CliContract, StrictExitsOneWhenTheVerdictIsNotMet) {
  const TempDir dir;
  const std::string config3 = "'" + LayoutPath("ghobadi2020-config3.json") + "'";
  // ams: a sphere the set does not cover.
  EXPECT_EQ(RunIn(dir, "ams " + config3 + " --sphere 100").exit_code, 0);
  const CliResult ams = RunIn(dir, "ams " + config3 + " --sphere 100 --strict");
  EXPECT_EQ(ams.exit_code, 1);
  EXPECT_THAT(ams.out, HasSubstr("NOT covered"));
  EXPECT_EQ(RunIn(dir, "ams " + config3 + " --sphere 0.01 --strict").exit_code, 0);
  // redundancy and reliability: a mission asking more than config3 gives.
  const std::string demanding =
      "'" +
      Config3With(dir, "demanding.json",
                  {{"redundancy_level", 5}, {"target_reliability", 0.999999999}}) +
      "'";
  EXPECT_EQ(RunIn(dir, "redundancy " + demanding).exit_code, 0);
  EXPECT_EQ(RunIn(dir, "redundancy " + demanding + " --strict").exit_code, 1);
  EXPECT_EQ(RunIn(dir, "redundancy " + config3 + " --strict").exit_code, 0);
  EXPECT_EQ(RunIn(dir, "reliability " + demanding).exit_code, 0);
  const CliResult reliability = RunIn(dir, "reliability " + demanding + " --strict --json");
  EXPECT_EQ(reliability.exit_code, 1);
  // The answer is still printed.
  EXPECT_TRUE(nlohmann::json::accept(reliability.out)) << reliability.out;
  EXPECT_EQ(RunIn(dir, "reliability " + config3 + " --strict").exit_code, 0);
}

// Issue 17: with mission.required_torque_Nm 0 (valid: no sphere), every command agrees there is no
// sphere; --sphere 0 says the same.
TEST(CliContract, ZeroRequiredTorqueIsNoSphereEverywhere) {
  const TempDir dir;
  const std::string zero = "'" + Config3With(dir, "zero.json", {{"required_torque_Nm", 0}}) + "'";
  const CliResult ams = RunIn(dir, "ams " + zero + " --json");
  ASSERT_EQ(ams.exit_code, 0) << ams.err;
  EXPECT_EQ(nlohmann::json::parse(ams.out)["sphere_source"], "none");
  EXPECT_TRUE(nlohmann::json::parse(ams.out)["sphere_radius"].is_null());
  const std::string config3 = "'" + LayoutPath("ghobadi2020-config3.json") + "'";
  const CliResult flag = RunIn(dir, "ams " + config3 + " --sphere 0 --json");
  ASSERT_EQ(flag.exit_code, 0) << flag.err;
  EXPECT_TRUE(nlohmann::json::parse(flag.out)["sphere_radius"].is_null());
  const CliResult audit = RunIn(dir, "audit " + zero + " --json");
  ASSERT_EQ(audit.exit_code, 0) << audit.err;
  EXPECT_TRUE(nlohmann::json::parse(audit.out)["sphere_radius"].is_null());
  const CliResult compare = RunIn(dir, "compare " + zero + " --samples 200");
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  EXPECT_THAT(compare.out, ::testing::Not(HasSubstr("for 0 after")));
  const CliResult compare_json = RunIn(dir, "compare " + zero + " --samples 200 --json");
  EXPECT_TRUE(nlohmann::json::parse(compare_json.out)["sphere_radius"].is_null());
#ifdef THRUSTSPACE_HAS_OSMESA
  const CliResult render = RunIn(dir, "render " + zero + " --size 64x64 --out z.png --json");
  ASSERT_EQ(render.exit_code, 0) << render.err;
  EXPECT_TRUE(nlohmann::json::parse(render.out)["sphere_radius"].is_null());
#endif
}

}  // namespace
}  // namespace thrustspace::testing
