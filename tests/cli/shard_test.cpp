// `audit --shard I/N` + `merge`: the merged output is the unsharded run's byte for byte (summary,
// JSONL, CSV) for N = 1, 2, 3, 7, full and k-bounded audits; merge refuses a missing, a duplicated,
// a foreign and a damaged shard with exit 3 naming it. `audit --checkpoint`: a run stopped after
// some pieces, or killed, continues on the same command to the unsharded run's output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using ::testing::HasSubstr;

struct Outputs {
  std::string summary, jsonl, csv;
};

Outputs Take(const TempDir& dir, const CliResult& r) {
  Outputs out{r.out, ReadBytes(dir.File("r.jsonl")), ReadBytes(dir.File("r.csv"))};
  std::filesystem::remove(dir.File("r.jsonl"));
  std::filesystem::remove(dir.File("r.csv"));
  return out;
}

// `audit PATH extra` with --jsonl, --csv and --json, against its shards merged.
void ExpectShardsOfPathMerge(const TempDir& dir, const std::string& path,
                             const std::string& extra) {
  const std::string command = "audit '" + path + "' --jsonl '" + dir.File("r.jsonl") + "' --csv '" +
                              dir.File("r.csv") + "' --json " + extra;
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const Outputs expected = Take(dir, whole);
  ASSERT_FALSE(expected.jsonl.empty());
  for (int n : {1, 2, 3, 7}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    std::string shards;
    for (int i = n - 1; i >= 0; --i) {  // any order
      const std::string file = dir.File("part" + std::to_string(i) + ".shard");
      const CliResult part = RunIn(dir, command + " --shard " + std::to_string(i) + "/" +
                                            std::to_string(n) + " --shard-out '" + file + "'");
      ASSERT_EQ(part.exit_code, 0) << part.err;
      EXPECT_FALSE(std::filesystem::exists(dir.File("r.jsonl")));  // a shard writes its file only
      shards += " '" + file + "'";
    }
    const CliResult merged = RunIn(dir, "merge" + shards);
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    const Outputs got = Take(dir, merged);
    EXPECT_EQ(got.summary, expected.summary);
    EXPECT_EQ(got.jsonl, expected.jsonl);
    EXPECT_EQ(got.csv, expected.csv);
  }
}

void ExpectShardsMergeToTheWholeRun(const std::string& layout, const std::string& extra) {
  const TempDir dir;
  ExpectShardsOfPathMerge(dir, LayoutPath(layout), extra);
}

// `command` run as `n` shards (files p0, p1, ... in `dir`; `each` sees every shard file), then
// merged: the merge's result.
CliResult ShardedThenMerged(const TempDir& dir, const std::string& command, int n,
                            const std::function<void(const std::string&)>& each = {}) {
  std::string shards;
  for (int i = 0; i < n; ++i) {
    const std::string file = dir.File("p" + std::to_string(i));
    const CliResult part = RunIn(dir, command + " --shard " + std::to_string(i) + "/" +
                                          std::to_string(n) + " --shard-out '" + file + "'");
    EXPECT_EQ(part.exit_code, 0) << part.err;
    if (each) each(file);
    shards += " '" + file + "'";
  }
  return RunIn(dir, "merge" + shards);
}

TEST(ShardMerge, FullAuditMergesByteForByte) {
  ExpectShardsMergeToTheWholeRun("ghobadi2020-config3.json", "");
}

TEST(ShardMerge, LargeFullAuditSummaryMerges) {
  // 2^18 subsets: the shard edges fall inside the audit's 32,768-subset chunks.
  const TempDir dir;
  const std::string command = "audit '" + LayoutPath("ghobadi2020-config1.json") + "' --json";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const CliResult merged = ShardedThenMerged(dir, command, 3);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(merged.out, whole.out);
}

TEST(ShardMerge, BoundedAuditMergesByteForByte) {
  ExpectShardsMergeToTheWholeRun("ghobadi2020-config1.json", "--max-failures 3 --tolerate 2");
}

TEST(ShardMerge, WrenchAuditMergesByteForByte) {
  ExpectShardsMergeToTheWholeRun("example-bus-geometric.json", "--space wrench");
}

// An audit over failure events (paper-scale: 38 jets off or stuck on, 24 failure groups, 100
// events): its shards are ranges of its tasks, records and summary merged byte for byte.
TEST(ShardMerge, EventAuditMergesByteForByte) {
  ExpectShardsMergeToTheWholeRun("shuttle-rcs-like.json", "--max-failures 2");
}

// Three events (161,700 combinations in tasks split for balance): the summaries merge, and the
// shards' record counts stay near an equal share.
TEST(ShardMerge, ThreeEventAuditSummaryMerges) {
  const TempDir dir;
  const std::string command =
      "audit '" + LayoutPath("shuttle-rcs-like.json") + "' --max-failures 3 --json";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const uint64_t combinations = nlohmann::json::parse(whole.out)["subsets_checked"];
#ifdef THRUSTSPACE_SANITIZED
  const std::vector<int> counts = {3};  // 4 runs of 161,700 combinations under the sanitizers
#else
  const std::vector<int> counts = {2, 7};
#endif
  for (int n : counts) {
    // Each shard's share: its summary line (the last) counts its combinations.
    const CliResult merged = ShardedThenMerged(dir, command, n, [&](const std::string& file) {
      const std::string bytes = ReadBytes(file);
      const std::size_t last = bytes.rfind('\n', bytes.size() - 2);
      const nlohmann::json footer = nlohmann::json::parse(bytes.substr(last + 1));
      uint64_t share = 0;
      for (uint64_t c : footer["summary"]["combinations_by_size"]) share += c;
      EXPECT_LT(static_cast<double>(share), 1.2 * static_cast<double>(combinations) / n);
    });
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_EQ(merged.out, whole.out);
  }
}

// audit --pure: paper 2's SPHERES, whose pure-torque slices are full, flat or empty by subset,
// with a sphere (the sizing travels as the parts' least unit radius): N = 1, 2, 3, 7 merge to the
// whole run's --json, JSONL and CSV, and in three shards to its text.
TEST(ShardMerge, PureAuditMergesByteForByte) {
  ExpectShardsMergeToTheWholeRun("spheres.json", "--pure torque --max-failures 2 --sphere 0.01");
  const TempDir dir;
  const std::string command =
      "audit '" + LayoutPath("spheres.json") + "' --pure force --max-failures 2 --sphere 0.05";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_THAT(whole.out, HasSubstr("a common max thrust of"));
  const CliResult merged = ShardedThenMerged(dir, command, 3);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(merged.out, whole.out);
}

TEST(ShardMerge, RefusesMissingDuplicatedForeignAndDamagedShards) {
  const TempDir dir;
  const std::string config3 = LayoutPath("ghobadi2020-config3.json");
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(RunIn(dir, "audit '" + config3 + "' --shard " + std::to_string(i) +
                             "/3 --shard-out '" + dir.File("s" + std::to_string(i)) + "'")
                  .exit_code,
              0);
  }
  ASSERT_EQ(RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config2.json") +
                           "' --shard 1/3 --shard-out '" + dir.File("foreign") + "'")
                .exit_code,
            0);
  const std::string s0 = " '" + dir.File("s0") + "'", s1 = " '" + dir.File("s1") + "'",
                    s2 = " '" + dir.File("s2") + "'";
  CliResult r = RunIn(dir, "merge" + s0 + s2);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("shards missing: 1"));
  r = RunIn(dir, "merge" + s0 + s1 + s1 + s2);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("shard 1 again"));
  r = RunIn(dir, "merge" + s0 + " '" + dir.File("foreign") + "'" + s2);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr(dir.File("foreign") + ": options: expected the same options"));
  // A shard that died half-way (no summary line) is named, to be rerun alone.
  const std::string bytes = ReadBytes(dir.File("s1"));
  dir.Write("cut", bytes.substr(0, bytes.rfind("{\"records\"")));
  r = RunIn(dir, "merge" + s0 + " '" + dir.File("cut") + "'" + s2);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr(dir.File("cut") + ": expected a complete shard"));
  EXPECT_EQ(r.out, "");
  r = RunIn(dir, "audit '" + config3 + "' --shard 3/3 --shard-out '" + dir.File("x") + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("--shard: expected I/N with 0 <= I < N"));
}

// A layout of n generic thrusters (arms spread over the sphere): 2^n subsets to audit.
std::string GenericLayout(const TempDir& dir, int n) {
  std::string thrusters;
  for (int i = 0; i < n; ++i) {
    const double a = 0.7 * i + 0.1, b = 1.3 * i * i + 0.2;
    thrusters += std::string(i ? "," : "") + "{\"torque_arm_m\": [" + std::to_string(std::cos(a)) +
                 ", " + std::to_string(std::sin(a) * std::cos(b)) + ", " +
                 std::to_string(std::sin(a) * std::sin(b)) + "]}";
  }
  return dir.Write("generic" + std::to_string(n) + ".json",
                   "{\"format\": \"thrustspace-layout/1\", \"defaults\": {\"max_thrust_N\": 1}, "
                   "\"thrusters\": [" +
                       thrusters + "]}");
}

// merge --jsonl/--csv/--plot F: the per-subset files written where merge is told (the same bytes);
// refused for shards that hold no records, and for other commands' shards.
TEST(ShardMerge, MergeWritesThePerSubsetFilesWhereItIsTold) {
  const TempDir dir;
  const std::string layout = "'" + LayoutPath("ghobadi2020-config3.json") + "'";
  const CliResult whole =
      RunIn(dir, "audit " + layout + " --jsonl '" + dir.File("w.jsonl") + "' --json");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  std::string shards;
  for (int i = 0; i < 2; ++i) {
    const std::string file = dir.File("p" + std::to_string(i));
    ASSERT_EQ(
        RunIn(dir, "audit " + layout + " --jsonl '" + dir.File("w.jsonl") + "' --json --shard " +
                       std::to_string(i) + "/2 --shard-out '" + file + "'")
            .exit_code,
        0);
    shards += " '" + file + "'";
  }
  const CliResult merged = RunIn(dir, "merge" + shards + " --jsonl '" + dir.File("m.jsonl") +
                                          "' --plot '" + dir.File("m.png") + "'");
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(merged.out, whole.out);
  EXPECT_EQ(ReadBytes(dir.File("m.jsonl")), ReadBytes(dir.File("w.jsonl")));
  EXPECT_TRUE(std::filesystem::exists(dir.File("m.png")));
  ASSERT_EQ(RunIn(dir, "audit " + layout + " --shard 0/1 --shard-out '" + dir.File("bare") + "'")
                .exit_code,
            0);
  const CliResult bare =
      RunIn(dir, "merge '" + dir.File("bare") + "' --csv '" + dir.File("m.csv") + "'");
  EXPECT_EQ(bare.exit_code, 3);
  EXPECT_THAT(bare.err, HasSubstr("--csv: expected shards that hold their records"));
  EXPECT_FALSE(std::filesystem::exists(dir.File("m.csv")));
}

// `with` stopped by the test aid after `stop` pieces: exit 130, nothing on stdout, none of
// `absent` written, the checkpoint kept and `saved` on stderr; then `partial` appended to it (a
// line cut short, as a kill mid-write leaves it) and the command rerun, its exit 0 checked.
CliResult StopThenResume(const TempDir& dir, const std::string& with, const std::string& checkpoint,
                         int stop, const std::string& saved, const std::vector<std::string>& absent,
                         const char* partial) {
  const CliResult cut = RunIn(dir, with, "THRUSTSPACE_STOP_AFTER_PIECES=" + std::to_string(stop));
  EXPECT_EQ(cut.exit_code, 130) << cut.err;
  EXPECT_THAT(cut.err, HasSubstr(saved));
  EXPECT_EQ(cut.out, "");
  for (const std::string& path : absent) EXPECT_FALSE(std::filesystem::exists(path)) << path;
  EXPECT_TRUE(std::filesystem::exists(checkpoint));
  if (std::FILE* f = std::fopen(checkpoint.c_str(), "ab")) {
    std::fputs(partial, f);
    std::fclose(f);
  }
  const CliResult resumed = RunIn(dir, with);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  return resumed;
}

// Stopped after 0, 1 and 2 pieces (4,096, then 8,192 subsets: 0, 4096 and 12288 of the 2^14
// subsets of a 14-thruster layout) (the test aid
// THRUSTSPACE_STOP_AFTER_PIECES stands for a kill at that point), with half a line left at the
// end as a kill mid-write leaves it: the rerun continues and writes the whole run's files.
TEST(Checkpoint, ResumedRunIsTheWholeRunByteForByte) {
  const TempDir dir;
  const std::string layout = GenericLayout(dir, 14);
  const std::string command = "audit '" + layout + "' --sphere 0.2 --jsonl '" +
                              dir.File("r.jsonl") + "' --csv '" + dir.File("r.csv") + "' --json";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const Outputs expected = Take(dir, whole);
  const std::string checkpoint = dir.File("run.checkpoint");
  const std::string with = command + " --checkpoint '" + checkpoint + "'";
  for (const auto& [stop, saved] :
       std::vector<std::pair<int, int>>{{0, 0}, {1, 4096}, {2, 12288}}) {
    SCOPED_TRACE("stopped after " + std::to_string(stop) + " pieces");
    const CliResult resumed = StopThenResume(
        dir, with, checkpoint, stop, std::to_string(saved) + " of 16384 subsets saved",
        {dir.File("r.jsonl"), dir.File("r.csv")}, "[12345,3,true,0,0.5");  // a record cut short
    if (stop > 0) {
      EXPECT_THAT(resumed.err, HasSubstr(std::to_string(saved) + " of 16384 subsets done"));
    }
    const Outputs got = Take(dir, resumed);
    EXPECT_EQ(got.summary, expected.summary);
    EXPECT_EQ(got.jsonl, expected.jsonl);
    EXPECT_EQ(got.csv, expected.csv);
    EXPECT_FALSE(std::filesystem::exists(checkpoint));  // removed once the outputs are written
  }
  // A checkpoint of another command is refused, naming it, and left alone.
  ASSERT_EQ(RunIn(dir, with, "THRUSTSPACE_STOP_AFTER_PIECES=1").exit_code, 130);
  const CliResult other =
      RunIn(dir, "audit '" + layout + "' --max-failures 3 --checkpoint '" + checkpoint + "'");
  EXPECT_EQ(other.exit_code, 3);
  EXPECT_THAT(other.err, HasSubstr(checkpoint + ": line 1: expected a checkpoint of this audit"));
  EXPECT_TRUE(std::filesystem::exists(checkpoint));
  const CliResult beside = RunIn(dir, with + " --shard 0/2 --shard-out '" + dir.File("s") + "'");
  EXPECT_EQ(beside.exit_code, 3);
  EXPECT_THAT(beside.err, HasSubstr("--checkpoint: expected no --shard or --mpi"));
}

// An event audit checkpointed in pieces of tasks (1, 2, 4, ... of its 200): stopped after 0, 1
// and 3 pieces, resumed to the whole run's summary, JSONL and CSV.
TEST(Checkpoint, EventAuditResumesByteForByte) {
  const TempDir dir;
  const std::string command = "audit '" + LayoutPath("shuttle-rcs-like.json") +
                              "' --max-failures 2 --jsonl '" + dir.File("r.jsonl") + "' --csv '" +
                              dir.File("r.csv") + "' --json";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const Outputs expected = Take(dir, whole);
  const std::string checkpoint = dir.File("events.checkpoint");
  const std::string with = command + " --checkpoint '" + checkpoint + "'";
  for (const auto& [stop, saved] : std::vector<std::pair<int, int>>{{0, 0}, {1, 1}, {3, 7}}) {
    SCOPED_TRACE("stopped after " + std::to_string(stop) + " pieces");
    const CliResult resumed = StopThenResume(
        dir, with, checkpoint, stop, std::to_string(saved) + " of 200 event tasks saved",
        {dir.File("r.jsonl"), dir.File("r.csv")}, "[[3,17],true,0,0.5");  // a record cut short
    if (stop > 0) {
      EXPECT_THAT(resumed.err, HasSubstr(std::to_string(saved) + " of 200 event tasks done"));
    }
    const Outputs got = Take(dir, resumed);
    EXPECT_EQ(got.summary, expected.summary);
    EXPECT_EQ(got.jsonl, expected.jsonl);
    EXPECT_EQ(got.csv, expected.csv);
    EXPECT_FALSE(std::filesystem::exists(checkpoint));
  }
}

// audit --pure --checkpoint: pieces of 16, 32, ... of SPHERES' 79 subsets; stopped after 0, 1
// and 2 pieces, resumed to the whole run's summary, JSONL and CSV.
TEST(Checkpoint, PureAuditResumesByteForByte) {
  const TempDir dir;
  const std::string command = "audit '" + LayoutPath("spheres.json") +
                              "' --pure torque --max-failures 2 --sphere 0.01 --jsonl '" +
                              dir.File("r.jsonl") + "' --csv '" + dir.File("r.csv") + "' --json";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const Outputs expected = Take(dir, whole);
  const std::string checkpoint = dir.File("pure.checkpoint");
  const std::string with = command + " --checkpoint '" + checkpoint + "'";
  for (const auto& [stop, saved] : std::vector<std::pair<int, int>>{{0, 0}, {1, 16}, {2, 48}}) {
    SCOPED_TRACE("stopped after " + std::to_string(stop) + " pieces");
    const CliResult resumed = StopThenResume(
        dir, with, checkpoint, stop, std::to_string(saved) + " of 79 subsets saved",
        {dir.File("r.jsonl"), dir.File("r.csv")}, "[\"{\\\"failed");  // a record cut short
    const Outputs got = Take(dir, resumed);
    EXPECT_EQ(got.summary, expected.summary);
    EXPECT_EQ(got.jsonl, expected.jsonl);
    EXPECT_EQ(got.csv, expected.csv);
    EXPECT_FALSE(std::filesystem::exists(checkpoint));
  }
}

// A batch (three layouts) with --checkpoint: stopped after 0 and 2 layouts, with half a line
// left, the rerun prints the uninterrupted batch's summary lines byte for byte.
TEST(Checkpoint, BatchResumesByteForByte) {
  const TempDir dir;
  const std::string command = "audit '" + LayoutPath("ghobadi2020-config3.json") + "' '" +
                              LayoutPath("shuttle-rcs-like.json") + "' '" +
                              LayoutPath("ghobadi2020-config2.json") + "' --max-failures 2";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const std::string checkpoint = dir.File("batch.checkpoint");
  const std::string with = command + " --checkpoint '" + checkpoint + "'";
  for (int stop : {0, 2}) {
    SCOPED_TRACE("stopped after " + std::to_string(stop) + " layouts");
    const CliResult resumed =
        StopThenResume(dir, with, checkpoint, stop, std::to_string(stop) + " of 3 layouts saved",
                       {}, "{\"part\":2,\"line\":\"{");
    if (stop > 0) {
      EXPECT_THAT(resumed.err, HasSubstr("2 of 3 layouts done"));
    }
    EXPECT_EQ(resumed.out, whole.out);
    EXPECT_FALSE(std::filesystem::exists(checkpoint));
  }
}

// A real SIGINT: sent once the checkpoint holds a piece (the sign, however slow the machine);
// the run leaves no output and the rerun gives the whole run's summary. (Should the audit have
// finished first, the comparison still holds.)
TEST(Checkpoint, InterruptedBySignalThenResumed) {
  const TempDir dir;
#ifdef THRUSTSPACE_SANITIZED
  const std::string layout = GenericLayout(dir, 19);  // 0.5 M subsets: 3 runs under the sanitizers
#else
  const std::string layout = GenericLayout(dir, 22);  // 4 M subsets in 256 pieces
#endif
  const std::string command = "audit '" + layout + "' --json --sphere 0.3";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const std::string checkpoint = dir.File("run.checkpoint");
  const std::string script = "'" + std::string(THRUSTSPACE_CLI) + "' " + command +
                             " --checkpoint '" + checkpoint + "' >'" + dir.File("out") + "' 2>'" +
                             dir.File("err") +
                             "' & pid=$!; while kill -0 $pid 2>/dev/null && ! grep -q "
                             "'\"range\":' '" +
                             checkpoint +
                             "' 2>/dev/null; do sleep 0.01; done; kill -INT $pid; "
                             "wait $pid; echo $?";
  FILE* pipe = ::popen(script.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[64] = {};
  const std::size_t n = std::fread(buffer, 1, sizeof buffer - 1, pipe);
  ::pclose(pipe);
  const std::string status(buffer, n);
  if (status == "130\n") {
    EXPECT_EQ(ReadBytes(dir.File("out")), "");
    EXPECT_TRUE(std::filesystem::exists(checkpoint));
    const CliResult resumed = RunIn(dir, command + " --checkpoint '" + checkpoint + "'");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_THAT(resumed.err, HasSubstr("subsets done"));
    EXPECT_EQ(resumed.out, whole.out);
  } else {
    EXPECT_EQ(status, "0\n") << ReadBytes(dir.File("err"));
    EXPECT_EQ(ReadBytes(dir.File("out")), whole.out);
  }
  EXPECT_FALSE(std::filesystem::exists(checkpoint));
}

// The files of an output folder, by name.
std::map<std::string, std::string> FolderFiles(const std::string& folder) {
  std::map<std::string, std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    out[entry.path().filename().string()] = ReadBytes(entry.path().string());
  return out;
}

// The fail-all sweep of the shard and checkpoint tests: configuration 3, every subset of at most
// two failures (37 runs) flown `duration` seconds (shorter under the sanitizers) into `out`.
struct FailAllSweep {
  std::string duration, command;
  std::map<std::string, std::string> files;  // the unsharded run's folder
  CliResult whole;
};

FailAllSweep RunFailAllSweep(const TempDir& dir, const std::string& out) {
  FailAllSweep sweep;
#ifdef THRUSTSPACE_SANITIZED
  sweep.duration = "10";  // 5 x 37 runs under the sanitizers
#else
  sweep.duration = "40";
#endif
  sweep.command = "simulate '" + LayoutPath("ghobadi2020-config3.json") + "' --fail-all 2 " +
                  "--duration " + sweep.duration + " --out '" + out + "' --json";
  sweep.whole = RunIn(dir, sweep.command);
  EXPECT_EQ(sweep.whole.exit_code, 0) << sweep.whole.err;
  sweep.files = FolderFiles(out);
  EXPECT_EQ(sweep.files.size(), 5u);
  return sweep;
}

// simulate --fail-all: N = 1, 2, 3, 7 shards merge into the unsharded run's folder (fail-all
// JSONL, CSV, PNG, scenario.json, summary.json) and stdout byte for byte; shards of the sweep
// written in any order; a shard of another sweep refused.
TEST(ShardMerge, FailAllSweepMergesByteForByte) {
  const TempDir dir;
  const std::string out = dir.File("sweep");
  const FailAllSweep sweep = RunFailAllSweep(dir, out);
  ASSERT_FALSE(HasFailure());
  const std::string& command = sweep.command;
  const CliResult& whole = sweep.whole;
  const std::map<std::string, std::string>& expected = sweep.files;
  const std::string other = std::to_string(std::stoi(sweep.duration) + 1);
  EXPECT_THAT(expected.at("summary.json"), HasSubstr("\"runs\": 37"));  // 1 + 8 + 28
  for (int n : {1, 2, 3, 7}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    std::filesystem::remove_all(out);
    std::string shards;
    for (int i = n - 1; i >= 0; --i) {
      const std::string file = dir.File("sweep" + std::to_string(i) + ".shard");
      const CliResult part = RunIn(dir, command + " --shard " + std::to_string(i) + "/" +
                                            std::to_string(n) + " --shard-out '" + file + "'");
      ASSERT_EQ(part.exit_code, 0) << part.err;
      EXPECT_FALSE(std::filesystem::exists(out));  // a shard writes its file only
      shards += " '" + file + "'";
    }
    const CliResult merged = RunIn(dir, "merge" + shards);
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_EQ(merged.out, whole.out);
    EXPECT_EQ(FolderFiles(out), expected);
  }
  // A shard of the same sweep with another duration is foreign.
  ASSERT_EQ(
      RunIn(dir, "simulate '" + LayoutPath("ghobadi2020-config3.json") +
                     "' --fail-all 2 --duration " + other + " --out '" + out +
                     "' --json --shard 1/2 " + "--shard-out '" + dir.File("other.shard") + "'")
          .exit_code,
      0);
  ASSERT_EQ(
      RunIn(dir, command + " --shard 0/2 --shard-out '" + dir.File("s0.shard") + "'").exit_code, 0);
  const CliResult foreign =
      RunIn(dir, "merge '" + dir.File("s0.shard") + "' '" + dir.File("other.shard") + "'");
  EXPECT_EQ(foreign.exit_code, 3);
  EXPECT_THAT(foreign.err, HasSubstr("expected the same options"));
  const CliResult missing = RunIn(dir, "merge '" + dir.File("s0.shard") + "'");
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_THAT(missing.err, HasSubstr("shards missing: 1"));
  // Nothing to spread without --fail-all.
  const CliResult single =
      RunIn(dir, "simulate '" + LayoutPath("ghobadi2020-config3.json") + "' --duration 5 --out '" +
                     dir.File("one") + "' --shard 0/2 --shard-out '" + dir.File("x") + "'");
  EXPECT_EQ(single.exit_code, 3);
  EXPECT_THAT(single.err, HasSubstr("--fail-all K beside it"));
}

// simulate --fail-all --checkpoint: stopped after 0, 1 and 5 of its 16 parts (the test aid
// THRUSTSPACE_STOP_AFTER_PIECES stands for a kill there), with half a line left at the end as a
// kill mid-write leaves it, the rerun continues and writes the uninterrupted run's folder and
// stdout byte for byte; a checkpoint of another sweep is refused, naming it.
TEST(Checkpoint, FailAllSweepResumesByteForByte) {
  const TempDir dir;
  const std::string out = dir.File("sweep");
  const FailAllSweep sweep = RunFailAllSweep(dir, out);
  ASSERT_FALSE(HasFailure());
  const std::string& command = sweep.command;
  const std::string& duration = sweep.duration;
  const CliResult& whole = sweep.whole;
  const std::map<std::string, std::string>& expected = sweep.files;
  const std::string checkpoint = dir.File("sweep.checkpoint");
  const std::string with = command + " --checkpoint '" + checkpoint + "'";
  for (int stop : {0, 1, 5}) {
    SCOPED_TRACE("stopped after " + std::to_string(stop) + " parts");
    std::filesystem::remove_all(out);
    const CliResult resumed =
        StopThenResume(dir, with, checkpoint, stop, std::to_string(stop) + " of 16 parts", {out},
                       "{\"part\":99,\"summary\":{\"first_run");  // a part cut short
    if (stop > 0) {
      EXPECT_THAT(resumed.err, HasSubstr(std::to_string(stop) + " of 16 parts done"));
    }
    EXPECT_EQ(resumed.out, whole.out);
    EXPECT_EQ(FolderFiles(out), expected);
    EXPECT_FALSE(std::filesystem::exists(checkpoint));  // removed once the folder is written
  }
  ASSERT_EQ(RunIn(dir, with, "THRUSTSPACE_STOP_AFTER_PIECES=1").exit_code, 130);
  const CliResult other = RunIn(dir, "simulate '" + LayoutPath("ghobadi2020-config3.json") +
                                         "' --fail-all 1 --duration " + duration + " --out '" +
                                         out + "' --json --checkpoint '" + checkpoint + "'");
  EXPECT_EQ(other.exit_code, 3);
  EXPECT_THAT(other.err, HasSubstr(checkpoint + ": line 1: expected a checkpoint of this sweep"));
  EXPECT_TRUE(std::filesystem::exists(checkpoint));
  const CliResult beside = RunIn(dir, with + " --shard 0/2 --shard-out '" + dir.File("s") + "'");
  EXPECT_EQ(beside.exit_code, 3);
  EXPECT_THAT(beside.err, HasSubstr("--checkpoint: expected no --shard or --mpi"));
}

// Configuration 3 with 2 deg misalignment and 2 % thrust error, written into `dir`.
std::string UncertainConfig3(const TempDir& dir) {
  std::ifstream in(LayoutPath("ghobadi2020-config3.json"));
  nlohmann::json layout = nlohmann::json::parse(in);
  layout["uncertainty"] = {{"direction_error_deg", 2.0}, {"thrust_error_fraction", 0.02}};
  return dir.Write("uncertain.json", layout.dump());
}

// audit --uncertain: each subset's certified bracket under 2 deg misalignment and 2 % thrust
// error (some subsets violated): N = 1, 2, 3, 7 shards merge to the whole run's --json, JSONL and
// CSV; a checkpoint stopped after 1 and 3 pieces (1, 2, 4, ... subsets) resumes to them.
TEST(ShardMerge, UncertainAuditMergesAndResumesByteForByte) {
  const TempDir dir;
  const std::string layout = UncertainConfig3(dir);
  ExpectShardsOfPathMerge(dir, layout, "--uncertain --max-failures 2");
  const std::string command = "audit '" + layout + "' --uncertain --max-failures 2 --jsonl '" +
                              dir.File("r.jsonl") + "' --csv '" + dir.File("r.csv") + "'";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_THAT(whole.out, HasSubstr("8 violated"));
  const Outputs expected = Take(dir, whole);
  const std::string checkpoint = dir.File("uncertain.checkpoint");
  const std::string with = command + " --checkpoint '" + checkpoint + "'";
  for (const auto& [stop, saved] : std::vector<std::pair<int, int>>{{1, 1}, {3, 7}}) {
    SCOPED_TRACE("stopped after " + std::to_string(stop) + " pieces");
    const CliResult resumed =
        StopThenResume(dir, with, checkpoint, stop, std::to_string(saved) + " of 37 subsets saved",
                       {dir.File("r.jsonl"), dir.File("r.csv")}, "[[1,4],0.04");
    const Outputs got = Take(dir, resumed);
    EXPECT_EQ(got.summary, expected.summary);
    EXPECT_EQ(got.jsonl, expected.jsonl);
    EXPECT_EQ(got.csv, expected.csv);
  }
}

// robust: the Monte Carlo in N = 1, 2, 3, 7 shards (7 > a shard's share of 20 samples: some
// shards hold 2), merged: the same --json summary and --jsonl as one run.
TEST(ShardMerge, RobustMonteCarloMergesByteForByte) {
  const TempDir dir;
  const std::string path = UncertainConfig3(dir);
  const std::string command = "robust '" + path + "' --samples 20 --max-failures 1 --no-margins " +
                              "--jsonl '" + dir.File("r.jsonl") + "' --json";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const std::string jsonl = ReadBytes(dir.File("r.jsonl"));
  EXPECT_THAT(whole.out, HasSubstr("\"monte_carlo\""));
  for (int n : {1, 2, 3, 7}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    std::filesystem::remove(dir.File("r.jsonl"));
    std::string shards;
    for (int i = 0; i < n; ++i) {
      const std::string file = dir.File("mc" + std::to_string(i) + ".shard");
      const CliResult part = RunIn(dir, command + " --shard " + std::to_string(i) + "/" +
                                            std::to_string(n) + " --shard-out '" + file + "'");
      ASSERT_EQ(part.exit_code, 0) << part.err;
      EXPECT_FALSE(std::filesystem::exists(dir.File("r.jsonl")));
      shards += " '" + file + "'";
    }
    const CliResult merged = RunIn(dir, "merge" + shards);
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_EQ(merged.out, whole.out);
    EXPECT_EQ(ReadBytes(dir.File("r.jsonl")), jsonl);
  }
  const CliResult none = RunIn(
      dir, "robust '" + path + "' --samples 0 --shard 0/2 --shard-out '" + dir.File("x") + "'");
  EXPECT_EQ(none.exit_code, 3);
  EXPECT_THAT(none.err, HasSubstr("Monte Carlo samples to spread"));
}

// robust --checkpoint: the Monte Carlo stopped after 0, 1 and 9 of its 16 parts (40 samples:
// parts of 2 and 3), with a half-written line, resumes into the uninterrupted run's --json and
// --jsonl byte for byte; a checkpoint of another seed is refused, naming it.
TEST(Checkpoint, RobustMonteCarloResumesByteForByte) {
  const TempDir dir;
  const std::string path = UncertainConfig3(dir);
  const std::string command = "robust '" + path + "' --samples 40 --max-failures 1 --no-margins " +
                              "--jsonl '" + dir.File("r.jsonl") + "' --json";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const std::string jsonl = ReadBytes(dir.File("r.jsonl"));
  const std::string checkpoint = dir.File("mc.checkpoint");
  const std::string with = command + " --checkpoint '" + checkpoint + "'";
  for (int stop : {0, 1, 9}) {
    SCOPED_TRACE("stopped after " + std::to_string(stop) + " parts");
    std::filesystem::remove(dir.File("r.jsonl"));
    const CliResult resumed =
        StopThenResume(dir, with, checkpoint, stop, std::to_string(stop) + " of 16 parts",
                       {dir.File("r.jsonl")}, "{\"part\":");  // a part cut short
    if (stop > 0) {
      EXPECT_THAT(resumed.err, HasSubstr(std::to_string(stop) + " of 16 parts done"));
    }
    EXPECT_EQ(resumed.out, whole.out);
    EXPECT_EQ(ReadBytes(dir.File("r.jsonl")), jsonl);
    EXPECT_FALSE(std::filesystem::exists(checkpoint));
  }
  ASSERT_EQ(RunIn(dir, with, "THRUSTSPACE_STOP_AFTER_PIECES=1").exit_code, 130);
  const CliResult other = RunIn(dir, with + " --seed 2");
  EXPECT_EQ(other.exit_code, 3);
  EXPECT_THAT(other.err,
              HasSubstr(checkpoint + ": line 1: expected a checkpoint of this robust run"));
  const CliResult none =
      RunIn(dir, "robust '" + path + "' --samples 0 --checkpoint '" + dir.File("y") + "'");
  EXPECT_EQ(none.exit_code, 3);
  EXPECT_THAT(none.err, HasSubstr("--checkpoint: expected Monte Carlo samples"));
}

// A batch over a folder: its layouts in N = 1, 2, 3, 7 shards of about equal work (7 > 5
// layouts: empty shards too), merged into the batch's summary lines byte for byte; --strict's
// exit code kept.
TEST(ShardMerge, BatchOverAFolderMergesByteForByte) {
  const TempDir dir;
  std::filesystem::create_directories(dir.File("batch"));
  for (const char* name :
       {"ghobadi2020-config1.json", "ghobadi2020-config2.json", "ghobadi2020-config3.json",
        "spheres.json", "example-bus-geometric.json"}) {
    std::filesystem::copy_file(LayoutPath(name), dir.File(std::string("batch/") + name));
  }
  const std::string command = "audit '" + dir.File("batch") + "' --max-failures 2 --strict";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 1) << whole.err;  // a layout of the batch misses its mission
  int lines = 0;
  for (char c : whole.out) lines += c == '\n';
  ASSERT_EQ(lines, 5);
  for (int n : {1, 2, 3, 7}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    std::string shards;
    for (int i = 0; i < n; ++i) {
      const std::string file = dir.File("batch" + std::to_string(i) + ".shard");
      const CliResult part = RunIn(dir, command + " --shard " + std::to_string(i) + "/" +
                                            std::to_string(n) + " --shard-out '" + file + "'");
      ASSERT_EQ(part.exit_code, 0) << part.err;
      EXPECT_EQ(part.out, "");
      shards += " '" + file + "'";
    }
    const CliResult merged = RunIn(dir, "merge" + shards);
    EXPECT_EQ(merged.exit_code, 1) << merged.err;
    EXPECT_EQ(merged.out, whole.out);
  }
  // A layout changed after the shards ran: refused.
  std::filesystem::copy_file(LayoutPath("ghobadi2020-config2.json"),
                             dir.File("batch/ghobadi2020-config1.json"),
                             std::filesystem::copy_options::overwrite_existing);
  const CliResult changed =
      RunIn(dir, "merge '" + dir.File("batch0.shard") + "' '" + dir.File("batch1.shard") + "' '" +
                     dir.File("batch2.shard") + "' '" + dir.File("batch3.shard") + "' '" +
                     dir.File("batch4.shard") + "' '" + dir.File("batch5.shard") + "' '" +
                     dir.File("batch6.shard") + "'");
  EXPECT_EQ(changed.exit_code, 3);
  EXPECT_THAT(changed.err, HasSubstr("layout files that have changed since"));
}

}  // namespace
}  // namespace thrustspace::testing
