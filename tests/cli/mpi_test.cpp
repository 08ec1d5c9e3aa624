// audit --mpi and simulate --fail-all --mpi under mpirun (-np 2 and 3 on localhost,
// --oversubscribe): the outputs equal the single-process run's byte for byte, full and k-bounded
// audits and a failure sweep; skipped where the build has no MPI.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

#ifdef THRUSTSPACE_MPIEXEC
CliResult RunMpi(const TempDir& dir, int ranks, const std::string& arguments) {
  // As root (CI containers) OpenMPI needs both variables; --oversubscribe: more ranks than cores.
  const std::string command = "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" +
                              std::string(THRUSTSPACE_MPIEXEC) + "' --oversubscribe -np " +
                              std::to_string(ranks) + " '" + THRUSTSPACE_CLI + "' " + arguments +
                              " 2> '" + dir.File("mpi-stderr.txt") + "'";
  CliResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = ReadBytes(dir.File("mpi-stderr.txt"));
  return result;
}
#endif

#ifdef THRUSTSPACE_MPIEXEC
// `args --mpi` under -np 2 and -np 3 prints what one process printed.
void ExpectStdoutOfRanks(const TempDir& dir, const std::string& args, const std::string& out) {
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    const CliResult mpi = RunMpi(dir, ranks, args + " --mpi");
    ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
    EXPECT_EQ(mpi.out, out);
  }
}
#endif

// `layout`: a file of layouts/, or (with `text`) the name of a layout written from `text`.
void ExpectMpiEqualsOneProcess(const std::string& layout, const std::string& extra,
                               const std::string& text = "") {
#ifndef THRUSTSPACE_MPIEXEC
  (void)layout;
  (void)extra;
  (void)text;
  GTEST_SKIP() << "built without MPI (THRUSTSPACE_MPI)";
#else
  const TempDir dir;
  const std::string path = text.empty() ? LayoutPath(layout) : dir.Write(layout, text);
  const std::string args = "audit '" + path + "' --jsonl '" + dir.File("r.jsonl") + "' --csv '" +
                           dir.File("r.csv") + "' --json --threads 1 " + extra;
  const CliResult one = RunIn(dir, args);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const std::string jsonl = ReadBytes(dir.File("r.jsonl")), csv = ReadBytes(dir.File("r.csv"));
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    std::filesystem::remove(dir.File("r.jsonl"));
    std::filesystem::remove(dir.File("r.csv"));
    const CliResult mpi = RunMpi(dir, ranks, args + " --mpi");
    ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
    EXPECT_EQ(mpi.out, one.out);  // rank 0 alone prints
    EXPECT_EQ(ReadBytes(dir.File("r.jsonl")), jsonl);
    EXPECT_EQ(ReadBytes(dir.File("r.csv")), csv);
  }
#endif
}

TEST(MpiAudit, FullAuditEqualsOneProcess) {
  ExpectMpiEqualsOneProcess("ghobadi2020-config3.json", "");
}

// Over failure events (100 events of 38 jets and 24 groups): pieces of its tasks.
TEST(MpiAudit, EventAuditEqualsOneProcess) {
  ExpectMpiEqualsOneProcess("shuttle-rcs-like.json", "--max-failures 2");
}

// The exact pure-torque slices of SPHERES after every subset of at most two failures.
TEST(MpiAudit, PureAuditEqualsOneProcess) {
  ExpectMpiEqualsOneProcess("spheres.json", "--pure torque --max-failures 2 --sphere 0.01");
}

// Configuration 3's certified brackets under 2 deg misalignment and 2 % thrust error.
TEST(MpiAudit, UncertainAuditEqualsOneProcess) {
  std::ifstream in(LayoutPath("ghobadi2020-config3.json"));
  nlohmann::json layout = nlohmann::json::parse(in);
  layout["uncertainty"] = {{"direction_error_deg", 2.0}, {"thrust_error_fraction", 0.02}};
  ExpectMpiEqualsOneProcess("uncertain.json", "--uncertain --max-failures 2", layout.dump());
}

TEST(MpiAudit, BoundedAuditEqualsOneProcess) {
  ExpectMpiEqualsOneProcess("ghobadi2020-config1.json", "--max-failures 3");
}

TEST(MpiAudit, LargeFullAuditSummaryEqualsOneProcess) {
#ifndef THRUSTSPACE_MPIEXEC
  GTEST_SKIP() << "built without MPI (THRUSTSPACE_MPI)";
#else
  const TempDir dir;
  const std::string args =
      "audit '" + LayoutPath("ghobadi2020-config1.json") + "' --json --threads 1";
  const CliResult one = RunIn(dir, args);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const CliResult mpi = RunMpi(dir, 3, args + " --mpi");
  ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
  EXPECT_EQ(mpi.out, one.out);
#endif
}

// simulate --fail-all --mpi: the output folder and stdout equal one process's byte for byte.
TEST(MpiFailAll, SweepEqualsOneProcess) {
#ifndef THRUSTSPACE_MPIEXEC
  GTEST_SKIP() << "built without MPI (THRUSTSPACE_MPI)";
#else
  const TempDir dir;
  const std::string out = dir.File("sweep");
  const std::string args = "simulate '" + LayoutPath("ghobadi2020-config3.json") +
                           "' --fail-all 2 --duration 40 --threads 1 --json --out '" + out + "'";
  const CliResult one = RunIn(dir, args);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  std::vector<std::string> names, bytes;
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    names.push_back(entry.path().filename().string());
    bytes.push_back(ReadBytes(entry.path().string()));
  }
  ASSERT_EQ(names.size(), 5u);
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    std::filesystem::remove_all(out);
    const CliResult mpi = RunMpi(dir, ranks, args + " --mpi");
    ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
    EXPECT_EQ(mpi.out, one.out);
    for (std::size_t k = 0; k < names.size(); ++k)
      EXPECT_EQ(ReadBytes(out + "/" + names[k]), bytes[k]) << names[k];
  }
#endif
}

// robust --mpi: the Monte Carlo samples over the ranks, the output one process's byte for byte.
TEST(MpiRobust, MonteCarloEqualsOneProcess) {
#ifndef THRUSTSPACE_MPIEXEC
  GTEST_SKIP() << "built without MPI (THRUSTSPACE_MPI)";
#else
  const TempDir dir;
  const std::string layout =
      dir.Write("uncertain.json",
                "{\"format\": \"thrustspace-layout/1\", \"defaults\": {\"max_thrust_N\": 1}, "
                "\"uncertainty\": {\"direction_error_deg\": 3}, \"thrusters\": ["
                "{\"position_m\": [1, 0, 0], \"direction\": [0, 1, 0]},"
                "{\"position_m\": [1, 0, 0], \"direction\": [0, -1, 0]},"
                "{\"position_m\": [0, 1, 0], \"direction\": [0, 0, 1]},"
                "{\"position_m\": [0, 1, 0], \"direction\": [0, 0, -1]},"
                "{\"position_m\": [0, 0, 1], \"direction\": [1, 0, 0]},"
                "{\"position_m\": [0, 0, 1], \"direction\": [-1, 0, 0]}]}");
  const std::string args = "robust '" + layout + "' --samples 40 --threads 1 --json";
  const CliResult one = RunIn(dir, args);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ExpectStdoutOfRanks(dir, args, one.out);
#endif
}

// audit FOLDER --mpi: the layouts of a batch over the ranks, the summary lines in order.
TEST(MpiAudit, BatchEqualsOneProcess) {
#ifndef THRUSTSPACE_MPIEXEC
  GTEST_SKIP() << "built without MPI (THRUSTSPACE_MPI)";
#else
  const TempDir dir;
  std::filesystem::create_directories(dir.File("batch"));
  for (const char* name : {"ghobadi2020-config1.json", "ghobadi2020-config2.json",
                           "ghobadi2020-config3.json", "spheres.json"}) {
    std::filesystem::copy_file(LayoutPath(name), dir.File(std::string("batch/") + name));
  }
  const std::string args = "audit '" + dir.File("batch") + "' --max-failures 2 --threads 1";
  const CliResult one = RunIn(dir, args);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ExpectStdoutOfRanks(dir, args, one.out);
#endif
}

// optimize --mpi: NSGA-II's batch evaluations (pagmo2's bfe) over the ranks in lockstep; the
// front and every file equal one process's byte for byte.
TEST(MpiOptimize, FrontEqualsOneProcess) {
#ifndef THRUSTSPACE_MPIEXEC
  GTEST_SKIP() << "built without MPI (THRUSTSPACE_MPI)";
#else
  const TempDir dir;
  const std::string common =
      "optimize --thrusters 8 --redundancy 1 --population 32 --generations 3 --polish 200 "
      "--threads 1 --reference '" +
      LayoutPath("ghobadi2020-config3.json") + "' --json --out '";
  const CliResult one = RunIn(dir, common + dir.File("one") + "'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    const std::string out = dir.File("mpi" + std::to_string(ranks));
    const CliResult mpi = RunMpi(dir, ranks, common + out + "' --mpi");
    ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
    EXPECT_EQ(mpi.out, one.out);
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.File("one"))) {
      const std::string name = entry.path().filename().string();
      EXPECT_EQ(ReadBytes(out + "/" + name), ReadBytes(entry.path().string())) << name;
      ++files;
    }
    EXPECT_GE(files, 4);  // front.json, front.png, summary.md and the front layouts
  }
#endif
}

}  // namespace
}  // namespace thrustspace::testing
