#pragma once

#include <stdexcept>
#include <vector>

namespace thrustspace::reliability {

// Beyond this many nodes in the failure function's diagram the construction stops with BddTooLarge.
// The bound is on the function itself (checked after every cut set is added, so the work before a
// refusal is bounded too: a 200-thruster random layout, 3,088 cut sets of ~98 thrusters, is refused
// after ~200 of them, in seconds), and it is deterministic: it does not depend on what BuDDy's
// shared table held before. Paper layouts need tens of nodes; structured 44-64 thruster layouts
// thousands.
inline constexpr int kMaxBddNodes = 500000;
// BuDDy's node table (20 bytes a node) is capped too, for the garbage between collections.
inline constexpr int kMaxBddTableNodes = 8 * kMaxBddNodes;
struct BddTooLarge : std::length_error {
  using std::length_error::length_error;
};

// The failure function of a layout, "some minimal cut set has failed entirely", as a binary
// decision diagram (BuDDy): OR over cut sets C of AND over i in C of x_i, x_i = thruster i failed.
// Its probability under independent failures is exact up to double rounding, for any number of
// thrusters the BDD stays small for (40-64 are routine). BuDDy is a process-wide library; every
// use here holds one lock.
class CutSetBdd {
 public:
  // `cut_sets`: thruster indices in [0, thrusters). An empty cut set means "always failed".
  // Throws BddTooLarge when the diagram would exceed kMaxBddNodes.
  CutSetBdd(int thrusters, const std::vector<std::vector<int>>& cut_sets);
  // The same over `variables` event variables, thruster i failed when any variable of
  // takes_out[i] is true (a thruster's own failure, its pod's, a valve closed on it...): OR over
  // cut sets C of AND over i in C of (OR over v in takes_out[i] of x_v).
  CutSetBdd(int variables, const std::vector<std::vector<int>>& cut_sets,
            const std::vector<std::vector<int>>& takes_out);
  ~CutSetBdd();
  CutSetBdd(const CutSetBdd&) = delete;
  CutSetBdd& operator=(const CutSetBdd&) = delete;

  // P(failed) for independent thruster failure probabilities q (size thrusters). Thread-safe: it
  // walks a compiled copy of the diagram, not BuDDy's tables.
  double failure_probability(const std::vector<double>& q) const;
  // dP(failed)/dq_i for every thruster in one reverse pass: since P is linear in each q_i, this is
  // P(failed | i failed) - P(failed | i works), the Birnbaum importance.
  std::vector<double> failure_gradient(const std::vector<double>& q) const;
  int nodes() const { return static_cast<int>(variable_.size()); }

 private:
  // Nodes in post-order (children first); child index -1 is false, -2 is true. The root is the
  // last node, or a constant when there are no nodes.
  std::vector<double> Values(const std::vector<double>& q) const;
  double Child(const std::vector<double>& values, int child) const {
    return child == -1 ? 0.0 : child == -2 ? 1.0 : values[child];
  }

  int thrusters_;
  bool constant_true_ = false;
  std::vector<int> variable_, low_, high_;
};

}  // namespace thrustspace::reliability
