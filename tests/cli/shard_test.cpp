// `audit --shard I/N` + `merge`: the merged output is the unsharded run's byte for byte (summary,
// JSONL, CSV) for N = 1, 2, 3, 7, full and k-bounded audits; merge refuses a missing, a duplicated,
// a foreign and a damaged shard with exit 3 naming it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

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

void ExpectShardsMergeToTheWholeRun(const std::string& layout, const std::string& extra) {
  const TempDir dir;
  const std::string command = "audit '" + LayoutPath(layout) + "' --jsonl '" + dir.File("r.jsonl") +
                              "' --csv '" + dir.File("r.csv") + "' --json " + extra;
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

TEST(ShardMerge, FullAuditMergesByteForByte) {
  ExpectShardsMergeToTheWholeRun("ghobadi2020-config3.json", "");
}

TEST(ShardMerge, LargeFullAuditSummaryMerges) {
  // 2^18 subsets: the shard edges fall inside the audit's 32,768-subset chunks.
  const TempDir dir;
  const std::string command = "audit '" + LayoutPath("ghobadi2020-config1.json") + "' --json";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  std::string shards;
  for (int i = 0; i < 3; ++i) {
    const std::string file = dir.File("p" + std::to_string(i));
    ASSERT_EQ(
        RunIn(dir, command + " --shard " + std::to_string(i) + "/3 --shard-out '" + file + "'")
            .exit_code,
        0);
    shards += " '" + file + "'";
  }
  const CliResult merged = RunIn(dir, "merge" + shards);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(merged.out, whole.out);
}

TEST(ShardMerge, BoundedAuditMergesByteForByte) {
  ExpectShardsMergeToTheWholeRun("ghobadi2020-config1.json", "--max-failures 3 --tolerate 2");
}

TEST(ShardMerge, WrenchAuditMergesByteForByte) {
  ExpectShardsMergeToTheWholeRun("example-bus-geometric.json", "--space wrench");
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

}  // namespace
}  // namespace thrustspace::testing
