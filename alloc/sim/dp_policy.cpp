#include "alloc/sim/dp_policy.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "geom/input_error.h"

namespace thrustspace::alloc::sim {
namespace {

constexpr char kCacheMagic[] = "thrustspace-dp-policy/1\n";
constexpr int kMaxPoints = 4000;
constexpr double kWeightScale = 1.0 / 65535.0;
constexpr double kMaxPairs = 1e8;
constexpr double kMaxPairStages = 2e11;  // uint16 bracket indices and a bounded table size

void Require(bool ok, const DpProblem& p, const char* field, const std::string& expected,
             double found) {
  geom::require(ok, "dp policy " + p.name, field, expected, found);
}

// One RK4 step of s1' = s2, s2' = gain u with u held over the step (exact for this system; kept
// as RK4 to follow the paper's algorithm for any channel model).
void Rk4(double s1, double s2, double u, double gain, double dt, double& n1, double& n2) {
  const double a = gain * u;
  const double k1x = s2, k1v = a;
  const double k2x = s2 + 0.5 * dt * k1v, k2v = a;
  const double k3x = s2 + 0.5 * dt * k2v, k3v = a;
  const double k4x = s2 + dt * k3v, k4v = a;
  n1 = s1 + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
  n2 = s2 + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
}

// The bracket of x in an increasing grid: index a in [0, n-2] and weight w in [0, 1] with
// x ≈ (1-w) g[a] + w g[a+1]; x is clamped to the grid.
void Bracket(const std::vector<double>& g, double x, int& a, double& w) {
  const int n = static_cast<int>(g.size());
  if (!(x > g.front())) {
    a = 0;
    w = 0.0;
    return;
  }
  if (!(x < g.back())) {
    a = n - 2;
    w = 1.0;
    return;
  }
  a = static_cast<int>(std::upper_bound(g.begin(), g.end(), x) - g.begin()) - 1;
  a = std::clamp(a, 0, n - 2);
  w = std::clamp((x - g[a]) / (g[a + 1] - g[a]), 0.0, 1.0);
}

std::uint64_t Fnv1a(const char* data, std::size_t size, std::uint64_t h = 1469598103934665603ull) {
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

std::string Hex(std::uint64_t v) {
  char buffer[20];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

template <typename T>
void Append(std::string& out, const T* data, std::size_t count) {
  out.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

std::string CacheFile(const DpProblem& p, const std::string& dir) {
  std::string name;
  for (char c : p.name) name += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  const std::string key = p.key();
  return (std::filesystem::path(dir) /
          ("dp-" + name + "-" + Hex(Fnv1a(key.data(), key.size())) + ".bin"))
      .string();
}

std::string Serialise(const DpPolicy& policy) {
  std::string out = kCacheMagic;
  out += policy.problem().key();
  out += '\n';
  const std::uint32_t n1 = static_cast<std::uint32_t>(policy.grid1().size());
  const std::uint32_t n2 = static_cast<std::uint32_t>(policy.grid2().size());
  Append(out, &n1, 1);
  Append(out, &n2, 1);
  Append(out, policy.grid1().data(), n1);
  Append(out, policy.grid2().data(), n2);
  Append(out, policy.table().data(), policy.table().size());
  const std::uint64_t sum = Fnv1a(out.data(), out.size());
  Append(out, &sum, 1);
  return out;
}

// The policy stored in `bytes`, or false when it is not a complete file for this problem.
bool Deserialise(const std::string& bytes, const DpProblem& problem, DpPolicy& policy) {
  const std::string head = std::string(kCacheMagic) + problem.key() + "\n";
  if (bytes.size() < head.size() + 16 || bytes.compare(0, head.size(), head) != 0) return false;
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + bytes.size() - 8, 8);
  if (Fnv1a(bytes.data(), bytes.size() - 8) != sum) return false;
  std::uint32_t n1 = 0, n2 = 0;
  std::size_t at = head.size();
  std::memcpy(&n1, bytes.data() + at, 4);
  std::memcpy(&n2, bytes.data() + at + 4, 4);
  at += 8;
  if (n1 != static_cast<std::uint32_t>(problem.points) || n2 != n1) return false;
  const std::size_t expected = at + 8 * (n1 + n2) + 4 * std::size_t{n1} * n2 + 8;
  if (bytes.size() != expected) return false;
  std::vector<double> g1(n1), g2(n2);
  std::vector<float> table(std::size_t{n1} * n2);
  std::memcpy(g1.data(), bytes.data() + at, 8 * n1);
  at += 8 * n1;
  std::memcpy(g2.data(), bytes.data() + at, 8 * n2);
  at += 8 * n2;
  std::memcpy(table.data(), bytes.data() + at, 4 * table.size());
  // The checksum only tells a torn write from a whole one: the content itself must be what this
  // problem computes to, or the file is not used. The grids are derived from the problem, so they
  // must equal it bit for bit; every action must be one of the problem's actions (finite, within
  // its bounds), so that a forged file cannot steer the vehicle.
  if (g1 != dp_grid(problem.state1_max, problem.points, problem.smallest_fraction) ||
      g2 != dp_grid(problem.state2_max, problem.points, problem.smallest_fraction)) {
    return false;
  }
  std::vector<float> allowed;
  for (double u : dp_actions(problem.action_min, problem.action_max, problem.actions)) {
    allowed.push_back(static_cast<float>(u));
  }
  std::sort(allowed.begin(), allowed.end());
  for (float value : table) {
    // (NaN compares equivalent to everything in a binary search: check it first.)
    if (!std::isfinite(value) || !std::binary_search(allowed.begin(), allowed.end(), value))
      return false;
  }
  policy = DpPolicy(problem, std::move(g1), std::move(g2), std::move(table));
  return true;
}

void WriteAtomically(const std::string& path, const std::string& bytes) {
  std::error_code ignored;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ignored);
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) return;
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::filesystem::remove(temporary, ignored);
      return;
    }
  }
  std::filesystem::rename(temporary, path, ignored);
  if (ignored) std::filesystem::remove(temporary, ignored);
}

// An exclusive flock(2) on a lock file beside a cache entry, held for the object's lifetime; it
// blocks until another holder releases it (no polling, no timeout).
class CacheLock {
 public:
  explicit CacheLock(const std::string& path) {
    std::error_code ignored;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ignored);
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ >= 0) {
      int rc;
      do {
        rc = ::flock(fd_, LOCK_EX);
      } while (rc != 0 && errno == EINTR);
      if (rc != 0) {
        ::close(fd_);
        fd_ = -1;
      }
    }
  }
  ~CacheLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  CacheLock(const CacheLock&) = delete;
  CacheLock& operator=(const CacheLock&) = delete;
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace

std::string DpProblem::key() const {
  // The version names the algorithm: bump it whenever the computation changes, so that no cache
  // file of an earlier version is ever reused.
  std::string k = "dp-v2";
  const std::pair<const char*, double> fields[] = {
      {"state1_max", state1_max},
      {"state2_max", state2_max},
      {"points", double(points)},
      {"smallest_fraction", smallest_fraction},
      {"actions", double(actions)},
      {"action_min", action_min},
      {"action_max", action_max},
      {"gain", gain},
      {"q1", q1},
      {"q2", q2},
      {"r", r},
      {"angle", angle ? 1.0 : 0.0},
      {"sine", angle && angle_error == AngleError::kSine ? 1.0 : 0.0},
      {"horizon_s", horizon_s},
      {"step_s", step_s}};
  for (const auto& [name, value] : fields)
    k += std::string(" ") + name + "=" + geom::format_number(value, 17);
  return k;
}

void check_dp_problem(const DpProblem& p) {
  Require(p.points >= 4 && p.points <= kMaxPoints && p.points % 2 == 0, p, "points",
          "an even number of grid points in [4, " + std::to_string(kMaxPoints) + "]", p.points);
  Require(p.smallest_fraction > 0.0 && p.smallest_fraction < 1.0, p, "smallest_fraction",
          "a fraction in (0, 1)", p.smallest_fraction);
  Require(std::isfinite(p.state1_max) && p.state1_max > 0.0, p, "state1_max", "a positive range",
          p.state1_max);
  Require(std::isfinite(p.state2_max) && p.state2_max > 0.0, p, "state2_max", "a positive range",
          p.state2_max);
  Require(p.actions >= 2 && p.actions <= 255, p, "actions", "2 to 255 actions", p.actions);
  Require(std::isfinite(p.action_min) && p.action_min <= 0.0, p, "action_min",
          "a bound <= 0 (the action 0 must be admissible)", p.action_min);
  Require(std::isfinite(p.action_max) && p.action_max >= 0.0 && p.action_max > p.action_min, p,
          "action_max", "a bound >= 0 and above action_min", p.action_max);
  Require(std::isfinite(p.gain) && p.gain > 0.0, p, "gain", "a positive gain", p.gain);
  Require(std::isfinite(p.q1) && p.q1 >= 0.0, p, "q1", "a weight >= 0", p.q1);
  Require(std::isfinite(p.q2) && p.q2 >= 0.0, p, "q2", "a weight >= 0", p.q2);
  Require(std::isfinite(p.r) && p.r > 0.0, p, "r", "a weight > 0", p.r);
  Require(std::isfinite(p.step_s) && p.step_s > 0.0, p, "step_s", "a positive step [s]", p.step_s);
  Require(std::isfinite(p.horizon_s) && p.horizon_s >= p.step_s && p.horizon_s / p.step_s <= 1e5, p,
          "horizon_s", "a horizon of 1 to 1e5 steps [s]", p.horizon_s);
  // Resource guards: the precomputed tables take 4 bytes per (state, action) pair, and every
  // stage visits each pair once (about 1 ns each).
  const double pairs = static_cast<double>(p.points) * p.points * p.actions;
  Require(pairs <= kMaxPairs, p, "points",
          "at most 1e8 (state, state, action) triples, 400 MB of tables (points^2 x actions); "
          "use fewer points or actions",
          pairs);
  Require(pairs * (p.horizon_s / p.step_s) <= kMaxPairStages, p, "horizon_s",
          "at most 2e11 triple-stages (points^2 x actions x horizon_s / step_s, several minutes); "
          "use a shorter horizon or a coarser grid",
          pairs * (p.horizon_s / p.step_s));
}

std::vector<double> dp_grid(double max, int points, double smallest_fraction) {
  const int half = points / 2;
  std::vector<double> grid(points);
  for (int k = 0; k < half; ++k) {
    const double f = half == 1 ? 1.0 : static_cast<double>(k) / (half - 1);
    const double v = max * std::pow(smallest_fraction, 1.0 - f);
    grid[half + k] = v;
    grid[half - 1 - k] = -v;
  }
  grid[points - 1] = max;
  grid[0] = -max;
  return grid;
}

std::vector<double> dp_actions(double min, double max, int count) {
  std::vector<double> u(count);
  int nearest = 0;
  for (int k = 0; k < count; ++k) {
    u[k] = min + (max - min) * k / (count - 1);
    if (std::abs(u[k]) < std::abs(u[nearest])) nearest = k;
  }
  u[nearest] = 0.0;
  return u;
}

DpPolicy::DpPolicy(DpProblem problem, std::vector<double> grid1, std::vector<double> grid2,
                   std::vector<float> action)
    : problem_(std::move(problem)),
      grid1_(std::move(grid1)),
      grid2_(std::move(grid2)),
      action_(std::move(action)) {}

double DpPolicy::action(double s1, double s2) const {
  if (action_.empty()) return 0.0;
  if (problem_.angle && std::abs(s1) > grid1_.back()) s1 = std::remainder(s1, 2.0 * M_PI);
  int a = 0, b = 0;
  double wa = 0.0, wb = 0.0;
  Bracket(grid1_, s1, a, wa);
  Bracket(grid2_, s2, b, wb);
  const double v00 = at(a, b), v01 = at(a, b + 1), v10 = at(a + 1, b), v11 = at(a + 1, b + 1);
  return (1.0 - wa) * ((1.0 - wb) * v00 + wb * v01) + wa * ((1.0 - wb) * v10 + wb * v11);
}

DpPolicy dp_policy(const DpProblem& p, int threads, const std::function<void(double)>& progress) {
  check_dp_problem(p);
  const std::vector<double> g1 = dp_grid(p.state1_max, p.points, p.smallest_fraction);
  const std::vector<double> g2 = dp_grid(p.state2_max, p.points, p.smallest_fraction);
  const std::vector<double> u = dp_actions(p.action_min, p.action_max, p.actions);
  const int n1 = p.points, n2 = p.points, na = p.actions;
  const std::size_t rows = static_cast<std::size_t>(n2) * na;  // (j, k) pairs

  // Steps 2 and 3, once: next states of every (s1_i, s2_j, u_k) by RK4, as interpolation brackets
  // and weights, and the stage cost g = A_i + B_j + C_k (the three terms of Eq. 21 are separable,
  // so three vectors hold the n1 x n2 x p array exactly).
  std::vector<std::uint16_t> index1(rows * n1);
  std::vector<std::uint16_t> weight1(rows * n1);  // w x 65535, rounded
  std::vector<int> index2(rows);
  std::vector<double> weight2(rows);
  for (int j = 0; j < n2; ++j) {
    for (int k = 0; k < na; ++k) {
      const std::size_t row = static_cast<std::size_t>(j) * na + k;
      for (int i = 0; i < n1; ++i) {
        double x = 0.0, v = 0.0, w = 0.0;
        int a = 0;
        Rk4(g1[i], g2[j], u[k], p.gain, p.step_s, x, v);
        Bracket(g1, x, a, w);
        index1[row * n1 + i] = static_cast<std::uint16_t>(a);
        weight1[row * n1 + i] = static_cast<std::uint16_t>(std::lround(w * 65535.0));
        if (i == 0) {
          Bracket(g2, v, index2[row], weight2[row]);
        }
      }
    }
  }
  std::vector<double> cost1(n1), cost2(n2), cost_u(na);
  for (int i = 0; i < n1; ++i) {
    const double e = !p.angle                             ? g1[i]
                     : p.angle_error == AngleError::kSine ? std::sin(g1[i])
                                                          : 2.0 * std::sin(g1[i] / 2.0);
    cost1[i] = 0.5 * p.q1 * e * e;
  }
  for (int j = 0; j < n2; ++j) cost2[j] = 0.5 * p.q2 * g2[j] * g2[j];
  for (int k = 0; k < na; ++k) cost_u[k] = 0.5 * p.r * u[k] * u[k];

  // Steps 4 and 5: J (stored j-major: value[j * n1 + i]) from the terminal cost 0, then N updates.
  const int stages = static_cast<int>(std::llround(p.horizon_s / p.step_s));
  std::vector<double> value(static_cast<std::size_t>(n1) * n2, 0.0), next(value.size());
  std::vector<std::uint8_t> best_action(value.size(), 0);
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::clamp(threads, 1, n2);

  auto update = [&](int j_begin, int j_end, bool last) {
    std::vector<double> best(n1), blend(n1);
    std::vector<std::uint8_t> arg(n1);
    for (int j = j_begin; j < j_end; ++j) {
      std::fill(best.begin(), best.end(), std::numeric_limits<double>::infinity());
      for (int k = 0; k < na; ++k) {
        const std::size_t row = static_cast<std::size_t>(j) * na + k;
        // J_prev along s1 at the next s2 (interpolated between its two grid rows) once per
        // (j, k), then interpolated along s1 at every next s1.
        const double wj = weight2[row];
        const double* r0 = value.data() + static_cast<std::size_t>(index2[row]) * n1;
        const double* r1 = r0 + n1;
        for (int i = 0; i < n1; ++i) blend[i] = r0[i] + wj * (r1[i] - r0[i]);
        const std::uint16_t* ia = index1.data() + row * n1;
        const std::uint16_t* wa = weight1.data() + row * n1;
        const double c = cost_u[k];
        const std::uint8_t kk = static_cast<std::uint8_t>(k);
        for (int i = 0; i < n1; ++i) {
          const int a = ia[i];
          const double total = c + blend[a] + wa[i] * kWeightScale * (blend[a + 1] - blend[a]);
          const bool better = total < best[i];
          best[i] = better ? total : best[i];
          arg[i] = better ? kk : arg[i];
        }
      }
      for (int i = 0; i < n1; ++i) {
        next[static_cast<std::size_t>(j) * n1 + i] = cost1[i] + cost2[j] + best[i];
        if (last) best_action[static_cast<std::size_t>(i) * n2 + j] = arg[i];
      }
    }
  };

  for (int stage = 0; stage < stages; ++stage) {
    const bool last = stage + 1 == stages;
    if (threads == 1) {
      update(0, n2, last);
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t) {
        pool.emplace_back(update, n2 * t / threads, n2 * (t + 1) / threads, last);
      }
      for (std::thread& thread : pool) thread.join();
    }
    value.swap(next);
    if (progress) progress(static_cast<double>(stage + 1) / stages);
  }

  std::vector<float> table(best_action.size());
  for (std::size_t k = 0; k < table.size(); ++k) table[k] = static_cast<float>(u[best_action[k]]);
  return DpPolicy(p, g1, g2, std::move(table));
}

DpPolicy cached_dp_policy(const DpProblem& problem, const std::string& dir, int threads,
                          const std::function<void(double)>& progress, bool* loaded) {
  check_dp_problem(problem);
  if (loaded) *loaded = false;
  if (dir.empty()) return dp_policy(problem, threads, progress);
  const std::string path = CacheFile(problem, dir);
  // Only a regular file of exactly the size this problem's policy takes is read (never a device
  // such as /dev/zero, never more than that size).
  const std::size_t head = std::strlen(kCacheMagic) + problem.key().size() + 1;
  const std::size_t n = static_cast<std::size_t>(problem.points);
  const std::size_t expected = head + 8 + 16 * n + 4 * n * n + 8;
  const auto try_load = [&](DpPolicy& policy) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error) ||
        std::filesystem::file_size(path, error) != expected || error) {
      return false;
    }
    std::ifstream in(path, std::ios::binary);
    std::string bytes(expected, '\0');
    return static_cast<bool>(in.read(bytes.data(), static_cast<std::streamsize>(expected))) &&
           Deserialise(bytes, problem, policy);
  };
  DpPolicy policy;
  if (!try_load(policy)) {
    // Two processes (or threads) that need the same missing policy compute it once: the second
    // waits on the first's lock and then reads its file. Without a writable cache folder there is
    // no lock and each computes its own.
    // The lock file goes once the entry is written, still under the lock: a waiter then holds a
    // lock on the removed file and finds the entry written; at worst (an unwritable entry) a
    // later caller computes the policy again. Nothing is left in the cache folder but entries.
    const std::string lock_path = path + ".lock";
    const CacheLock lock(lock_path);
    if (!lock.held() || !try_load(policy)) {
      policy = dp_policy(problem, threads, progress);
      WriteAtomically(path, Serialise(policy));
      if (lock.held()) ::unlink(lock_path.c_str());
      return policy;
    }
  }
  if (loaded) *loaded = true;
  if (progress) progress(1.0);
  return policy;
}

std::string default_policy_cache_dir() {
  if (const char* d = std::getenv("THRUSTSPACE_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) {
    return (std::filesystem::path(d) / "thrustspace").string();
  }
  if (const char* d = std::getenv("HOME"); d && *d) {
    return (std::filesystem::path(d) / ".cache" / "thrustspace").string();
  }
  return "";
}

}  // namespace thrustspace::alloc::sim
