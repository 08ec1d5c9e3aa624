#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace thrustspace::alloc::sim {

// Paper 2 section 3.1: a dynamic-programming policy for one 2-state channel,
//   s1' = s2,  s2' = gain * u      (Eq. 13: s1 = position [m], s2 = velocity [m/s], gain = 1/m;
//                                   Eq. 14: s1 = angle [rad], s2 = rate [rad/s], gain = 1/J_i),
// with the stage cost g = (q1 e(s1)^2 + q2 s2^2 + r u^2) / 2 (Eq. 11), e(s1) = s1, or for an angle
// 2 sin(s1 / 2) (zero at whole turns only) or Eq. 18's sin(s1) as printed (zero at half turns too),
// no terminal cost (section 4), horizon_s / step_s stages of step_s (Δt = 1 s).
enum class AngleError {
  kHalfAngleSine,  // e = 2 sin(theta / 2): theta for small errors, 0 only at multiples of 2 pi
  kSine,           // e = sin(theta): Eq. 18 as printed; also 0 at odd multiples of pi
};

struct DpProblem {
  std::string name;          // for messages and the cache file name ("position", "attitude-x")
  double state1_max = 40.0;  // grid over [-state1_max, state1_max] [m or rad]
  double state2_max = 1.5;   // grid over [-state2_max, state2_max] [m/s or rad/s]
  int points = 700;          // per state, logarithmically spaced (paper: 700)
  // The smallest |grid value| as a fraction of the range: the positive half is
  // max * geomspace(smallest_fraction, 1, points / 2) and the negative half its mirror.
  double smallest_fraction = 1e-4;
  int actions = 41;          // linearly spaced in [action_min, action_max]; the one nearest 0 is 0
  double action_min = -1.0;  // [N or N·m]
  double action_max = 1.0;   // [N or N·m]
  double gain = 1.0;         // [1/kg or 1/(kg·m²)]
  double q1 = 1.0;
  double q2 = 1.0;
  double r = 1.0;
  bool angle = false;  // s1 is an angle: the cost uses angle_error(s1) instead of s1
  AngleError angle_error = AngleError::kHalfAngleSine;
  double horizon_s = 500.0;  // [s] T_final
  double step_s = 1.0;       // [s] Δt

  // The parameters as one line of text: the cache key and the file's self-description.
  std::string key() const;
};

// Throws geom::InputError (source "dp policy <name>") for points < 4 or odd, actions < 2, a range
// that is not positive, action_min > 0 or action_max < 0, negative weights, r <= 0, ...
void check_dp_problem(const DpProblem& problem);

// The optimal first-stage action on the grid (U*(i, j) of the paper's step 5).
class DpPolicy {
 public:
  DpPolicy() = default;
  DpPolicy(DpProblem problem, std::vector<double> grid1, std::vector<double> grid2,
           std::vector<float> action);

  const DpProblem& problem() const { return problem_; }
  const std::vector<double>& grid1() const { return grid1_; }
  const std::vector<double>& grid2() const { return grid2_; }
  // Row-major points x points: action(i, j) at index i * points + j.
  const std::vector<float>& table() const { return action_; }
  float at(int i, int j) const { return action_[static_cast<std::size_t>(i) * grid2_.size() + j]; }

  // The action for a continuous state: bilinear interpolation in the table, states clamped to the
  // grid; an angle s1 is first wrapped into (-pi, pi] when the grid does not reach it.
  double action(double s1, double s2) const;

 private:
  DpProblem problem_;
  std::vector<double> grid1_, grid2_;
  std::vector<float> action_;
};

// The grid of one state: `points` values, symmetric, logarithmically spaced, increasing.
std::vector<double> dp_grid(double max, int points, double smallest_fraction);
// The actions: `count` values linearly spaced over [min, max], the one nearest 0 set to 0.
std::vector<double> dp_actions(double min, double max, int count);

// Computes the policy by the paper's algorithm: the next states of every (state, action) pair by
// one RK4 step and their interpolation brackets and weights, and the stage costs, are computed
// once; then horizon_s / step_s backward steps of J = min_u {g + J_prev(next)} (Eq. 23), each
// spread over `threads` threads (0: hardware concurrency). Bitwise the same for any thread count.
// `progress` receives the fraction done.
DpPolicy dp_policy(const DpProblem& problem, int threads = 0,
                   const std::function<void(double)>& progress = {});

// dp_policy() through a cache folder: the file `<dir>/dp-<name>-<hash of key()>.bin` is read when
// its stored key equals problem.key() and its checksum holds; otherwise the policy is computed and
// written (atomically). An empty dir disables the cache. `loaded` (if given) tells which happened.
// A cache folder that cannot be created or written only costs the write (the policy is returned).
DpPolicy cached_dp_policy(const DpProblem& problem, const std::string& dir, int threads = 0,
                          const std::function<void(double)>& progress = {}, bool* loaded = nullptr);

// The default cache folder: $THRUSTSPACE_CACHE_DIR, else $XDG_CACHE_HOME/thrustspace, else
// $HOME/.cache/thrustspace; empty when none is set.
std::string default_policy_cache_dir();

}  // namespace thrustspace::alloc::sim
