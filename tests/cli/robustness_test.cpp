// Issue 25's probe, kept as tests: nothing a command writes destroys what was there (devices,
// FIFOs, links, the previous run's folder, under injected faults and signals), and inputs that
// used to crash or run without end exit with a clear refusal.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"
#include "tests/cli/folder_snapshot.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kConfig3 = "'" + LayoutPath("ghobadi2020-config3.json") + "'";

TEST(Robustness, DevicesFifosAndLinksAreNeverReplacedByAFile) {
  const TempDir dir;
  const std::string fifo = dir.File("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::vector<std::string> specials = {fifo};
  const std::string device = dir.File("fakenull");
  if (::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0)
    specials.push_back(device);  // as root
  const std::string to_stdout = dir.File("stdout-link");
  fs::create_symlink("/proc/self/fd/1", to_stdout);
  specials.push_back(to_stdout);
  for (const std::string& target : specials) {
    SCOPED_TRACE(target);
    const bool was_link = fs::is_symlink(fs::symlink_status(target));
    for (const std::string& command : {"audit " + kConfig3 + " --jsonl '" + target + "'",
                                       "audit " + kConfig3 + " --plot '" + target + "'",
                                       "reliability " + kConfig3 + " --curve '" + target + "'"}) {
      const CliResult r = RunIn(dir, command);
      EXPECT_EQ(r.exit_code, 3) << command << "\n" << r.err;
      // A device or FIFO is named as such; a link to a pipe names nothing a file could be.
      EXPECT_THAT(r.err,
                  HasSubstr(was_link ? "expected a" : "expected a regular file or a new file name"))
          << command;
    }
    EXPECT_EQ(fs::is_symlink(fs::symlink_status(target)), was_link);
    if (!was_link) {
      EXPECT_FALSE(fs::is_regular_file(target)) << "replaced by a regular file";
    }
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_TRUE(Temporaries(dir.path().string()).empty());
  // A link to a regular file: the file is written, the link stays.
  const std::string real = dir.Write("real.jsonl", "old\n");
  const std::string link = dir.File("link.jsonl");
  fs::create_symlink(real, link);
  ASSERT_EQ(RunIn(dir, "audit " + kConfig3 + " --jsonl '" + link + "'").exit_code, 0);
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_THAT(ReadBytes(real), HasSubstr("\"failed\""));
}

TEST(Robustness, TwoOutputsNamingOneFileAreRefused) {
  const TempDir dir;
  const std::string out = dir.File("same");
  const CliResult r =
      RunIn(dir, "audit " + kConfig3 + " --jsonl '" + out + "' --csv '" + out + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("--csv: expected a file other than --jsonl's"));
  EXPECT_FALSE(fs::exists(out));
}

// The folder commit under an injected fault at every write, the swap and the hard link that keeps
// a user's file, and a signal at every write: the previous run's folder is intact each time and no
// temporary is left (THRUSTSPACE_INJECT_FAULT, cli/output_guard.h).
void CheckFolderCommitUnderFaults(const std::string& command_before_out, int files) {
  const TempDir dir;
  const std::string out = dir.File("out");
  ASSERT_EQ(RunIn(dir, command_before_out + " --out '" + out + "'").exit_code, 0);
  dir.Write("out/notes.txt", "the user's own notes\n");  // kept across runs
  const std::map<std::string, std::string> before = Snapshot(out);
  ASSERT_EQ(static_cast<int>(before.size()), files + 1);
  std::vector<std::pair<std::string, int>> faults = {{"rename:1", 3}, {"link:1", 3}};
  for (int k = 1; k <= files; ++k) {
    faults.push_back({"write:" + std::to_string(k), 3});
    faults.push_back({"signal:" + std::to_string(k), 128 + 15});
  }
  for (const auto& [fault, code] : faults) {
    SCOPED_TRACE(fault);
    const CliResult r = RunIn(dir, command_before_out + " --out '" + out + "'",
                              "THRUSTSPACE_INJECT_FAULT=" + fault);
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_EQ(Snapshot(out), before) << "the previous folder changed";
    EXPECT_TRUE(Temporaries(dir.path().string()).empty());
  }
  // Without a fault the new run replaces the files and keeps the user's.
  ASSERT_EQ(RunIn(dir, command_before_out + " --out '" + out + "'").exit_code, 0);
  EXPECT_EQ(ReadBytes(out + "/notes.txt"), "the user's own notes\n");
  EXPECT_TRUE(Temporaries(dir.path().string()).empty());
}

TEST(Robustness, SimulationFolderSurvivesEveryInjectedFault) {
  CheckFolderCommitUnderFaults("simulate " + kConfig3 + " --duration 20", 8);  // with scenario.json
}

TEST(Robustness, AFolderInTheWayIsRefusedBeforeAnyChange) {
  const TempDir dir;
  const std::string out = dir.File("out");
  ASSERT_EQ(RunIn(dir, "simulate " + kConfig3 + " --duration 20 --out '" + out + "'").exit_code, 0);
  fs::remove(out + "/euler.png");
  fs::create_directory(out + "/euler.png");
  const std::map<std::string, std::string> files_before = Snapshot(out);
  const CliResult r = RunIn(dir, "simulate " + kConfig3 + " --duration 20 --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(
      r.err,
      HasSubstr("euler.png: expected a regular file this command may replace, found a folder"));
  for (const auto& [name, bytes] : files_before)
    EXPECT_EQ(ReadBytes(out + "/" + name), bytes) << name;
  EXPECT_TRUE(fs::is_directory(out + "/euler.png"));
}

// SIGTERM and SIGHUP stop the audit like Ctrl-C: no output and no hidden temporary is left.
TEST(Robustness, TerminationSignalsLeaveNoTemporaries) {
  const TempDir dir;
  std::string thrusters;
  for (int i = 0; i < 22; ++i) {
    const double a = 0.7 * i + 0.1, b = 1.3 * i * i + 0.2;
    thrusters += std::string(i ? "," : "") + "{\"torque_arm_m\": [" + std::to_string(std::cos(a)) +
                 ", " + std::to_string(std::sin(a) * std::cos(b)) + ", " +
                 std::to_string(std::sin(a) * std::sin(b)) + "]}";
  }
  const std::string layout = dir.Write("long.json",
                                       "{\"format\": \"thrustspace-layout/1\", \"defaults\": "
                                       "{\"max_thrust_N\": 1}, \"thrusters\": [" +
                                           thrusters + "]}");
  for (const auto& [signal, code] :
       std::vector<std::pair<std::string, int>>{{"TERM", 143}, {"HUP", 129}}) {
    SCOPED_TRACE(signal);
    const std::string out = dir.File("out.jsonl"), csv = dir.File("out.csv");
    // Wait for the sign that the outputs (and the handler before them) exist, then signal.
    const std::string script = "'" + std::string(THRUSTSPACE_CLI) + "' audit '" + layout +
                               "' --jsonl '" + out + "' --csv '" + csv + "' 2>'" + dir.File("err") +
                               "' & pid=$!; while kill -0 $pid 2>/dev/null && [ -z \"$(ls -a '" +
                               dir.path().string() +
                               "' | grep -F .tmp.)\" ]; do sleep 0.01; done; kill -" + signal +
                               " $pid; wait $pid; echo $?";
    FILE* pipe = ::popen(script.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    char buffer[64] = {};
    const std::size_t n = std::fread(buffer, 1, sizeof buffer - 1, pipe);
    ::pclose(pipe);
    EXPECT_EQ(std::string(buffer, n), std::to_string(code) + "\n");
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(csv));
    EXPECT_TRUE(Temporaries(dir.path().string()).empty());
  }
}

TEST(Robustness, EveryThrusterFailedIsAnAnswerNotACrash) {
  const TempDir dir;
  const std::string all = " --fail 1,2,3,4,5,6,7,8";
  for (const char* allocator : {"pinv", "rpi", "direct", "lp", "qp", "enum"}) {
    SCOPED_TRACE(allocator);
    const CliResult r = RunIn(dir, "alloc " + kConfig3 + " --allocator " + allocator +
                                       " --torque=0.1,0,0" + all + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json out = json::parse(r.out);  // stdout is clean JSON (GLPK prints nothing there)
    EXPECT_EQ(out["status"], "infeasible");
    EXPECT_EQ(out["thrust_N"], json::parse("[0, 0, 0, 0, 0, 0, 0, 0]"));
  }
  const CliResult compare = RunIn(dir, "compare " + kConfig3 + all + " --json");
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  EXPECT_EQ(json::parse(compare.out)["ams_volume"], 0.0);
  const CliResult simulate = RunIn(
      dir, "simulate " + kConfig3 + all + " --duration 20 --out '" + dir.File("s") + "' --json");
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  EXPECT_EQ(json::parse(simulate.out)["verdict"], "fail");
  EXPECT_EQ(RunIn(dir, "compare " + kConfig3 + " --max-failures 65").exit_code, 2);
}

TEST(Robustness, AuditsThatWouldTakeHoursAreRefusedUpFront) {
  const TempDir dir;
  std::string thrusters;
  for (int i = 0; i < 64; ++i) {
    const double a = 0.37 * i + 0.1, b = 2.1 * i + 0.3;
    thrusters += std::string(i ? "," : "") + "{\"torque_arm_m\": [" + std::to_string(std::cos(a)) +
                 ", " + std::to_string(std::sin(a) * std::cos(b)) + ", " +
                 std::to_string(std::sin(a) * std::sin(b)) + "]}";
  }
  const std::string layout = dir.Write("sixty-four.json",
                                       "{\"format\": \"thrustspace-layout/1\", \"defaults\": "
                                       "{\"max_thrust_N\": 1}, \"thrusters\": [" +
                                           thrusters + "]}");
  for (int k : {6, 10}) {
    SCOPED_TRACE(k);
    const CliResult r = RunIn(dir, "audit '" + layout + "' --max-failures " + std::to_string(k));
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_THAT(r.err, HasSubstr("--max-failures: expected an audit estimated at most one hour "
                                 "(--max-failures 5 fits; --allow-long runs it anyway)"));
    EXPECT_THAT(r.err, HasSubstr("hours"));
  }
  // Within the estimate it runs, streaming (no list of every subset in memory first).
  const CliResult two = RunIn(dir, "audit '" + layout + "' --max-failures 2 --json");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(json::parse(two.out)["subsets_checked"], 1 + 64 + 2016);
}

TEST(Robustness, MessagesNameWhatIsWrong) {
  const TempDir dir;
  const CliResult certain = RunIn(
      dir, "mission-size --dimensions 3 --duration 1e6 --failure-rate 1e-2 --target 0.995 --json");
  ASSERT_EQ(certain.exit_code, 0) << certain.err;
  EXPECT_EQ(json::parse(certain.out)["sized"], false);
  EXPECT_TRUE(json::parse(certain.out)["thrusters_per_channel"].is_null());
  const CliResult near_one = RunIn(dir,
                                   "mission-size --dimensions 3 --duration 400 --failure-rate 1e-4 "
                                   "--target 0.9999999999999999 --json");
  ASSERT_EQ(near_one.exit_code, 0) << near_one.err;
  EXPECT_EQ(json::parse(near_one.out)["thrusters_per_channel"], 12);
  const CliResult redundancy =
      RunIn(dir, "optimize --thrusters 8 --redundancy -1 --out '" + dir.File("o") + "'");
  EXPECT_EQ(redundancy.exit_code, 3);
  EXPECT_THAT(redundancy.err, HasSubstr("--redundancy"));
  const CliResult duration =
      RunIn(dir, "optimize --thrusters 8 --duration 0 --out '" + dir.File("o") + "'");
  EXPECT_EQ(duration.exit_code, 3);
  EXPECT_THAT(duration.err, HasSubstr("--duration"));
  EXPECT_FALSE(fs::exists(dir.File("o")));
}

}  // namespace
}  // namespace thrustspace::testing
