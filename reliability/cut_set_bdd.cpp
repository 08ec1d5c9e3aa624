#include "reliability/cut_set_bdd.h"

#include <bdd.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace thrustspace::reliability {
namespace {

std::mutex& Lock() {
  static std::mutex lock;
  return lock;
}

int g_error = 0;
void OnError(int code) { g_error = code; }  // BuDDy's default handler would exit the process

// Initialises BuDDy once, with at least `variables` variables. Call with the lock held.
void Prepare(int variables) {
  static bool ready = false;
  if (!ready) {
    bdd_init(1 << 20, 1 << 16);
    bdd_error_hook(OnError);
    bdd_gbc_hook(nullptr);  // no garbage-collection chatter on stdout
    bdd_setmaxincrease(1 << 22);
    // A bound on the node table (20 bytes a node: 80 MB), so that memory stays bounded between
    // the function-size checks of the constructor.
    bdd_setmaxnodenum(kMaxBddTableNodes);
    ready = true;
  }
  if (bdd_varnum() < variables) bdd_setvarnum(variables);
}

void Check(const char* what) {
  if (g_error != 0) {
    const int code = g_error;
    g_error = 0;
    if (code == BDD_NODENUM || code == BDD_MEMORY) {
      bdd_gbc();  // give the table back for the next layout
      throw BddTooLarge(std::string("BuDDy's node table is full (") +
                        std::to_string(kMaxBddTableNodes) + " nodes) " + what);
    }
    throw std::runtime_error(std::string("BuDDy ") + what + ": " + bdd_errstring(code));
  }
}

}  // namespace

CutSetBdd::CutSetBdd(int thrusters, const std::vector<std::vector<int>>& cut_sets)
    : CutSetBdd(thrusters, cut_sets, {}) {}

CutSetBdd::CutSetBdd(int variables, const std::vector<std::vector<int>>& cut_sets,
                     const std::vector<std::vector<int>>& takes_out)
    : thrusters_(variables) {
  // The diagram's variable order: each variable where the first thruster it takes off comes
  // (thruster order), so that a pod's or a manifold's variable sits beside its members'; unused
  // variables last. BuDDy's variable k is then the event original[k].
  std::vector<int> level(variables, -1), original;
  for (const std::vector<int>& vars : takes_out) {
    for (int v : vars) {
      if (level.at(v) < 0) {
        level[v] = static_cast<int>(original.size());
        original.push_back(v);
      }
    }
  }
  for (int v = 0; v < variables; ++v) {
    if (level[v] < 0) {
      level[v] = static_cast<int>(original.size());
      original.push_back(v);
    }
  }
  std::lock_guard<std::mutex> guard(Lock());
  Prepare(std::max(variables, 1));
  bdd failed = bddfalse;
  for (std::size_t k = 0; k < cut_sets.size(); ++k) {
    std::vector<int> cut = cut_sets[k];
    std::sort(cut.begin(), cut.end());
    bdd all = bddtrue;
    // From the last variable up, so that each conjunction only adds a node on top (linear).
    for (auto i = cut.rbegin(); i != cut.rend(); ++i) {
      if (takes_out.empty()) {
        all &= bdd_ithvar(*i);
        continue;
      }
      bdd out = bddfalse;
      for (int v : takes_out.at(*i)) out |= bdd_ithvar(level[v]);
      all &= out;
    }
    failed |= all;
    Check("building the cut-set function");
    const int size = bdd_nodecount(failed);
    if (size > kMaxBddNodes) {
      throw BddTooLarge("its diagram passed " + std::to_string(kMaxBddNodes) + " nodes (" +
                        std::to_string(size) + ") after " + std::to_string(k + 1) + " of the " +
                        std::to_string(cut_sets.size()) + " cut sets");
    }
  }
  // Compile to arrays in post-order, so that evaluation needs neither BuDDy nor its lock.
  const int root = failed.id();
  constant_true_ = root == 1;
  if (root <= 1) return;
  std::unordered_map<int, int> index;
  std::vector<std::pair<int, bool>> stack = {{root, false}};
  while (!stack.empty()) {
    auto [node, expanded] = stack.back();
    stack.pop_back();
    if (node <= 1 || index.count(node)) continue;
    if (!expanded) {
      stack.push_back({node, true});
      stack.push_back({bdd_high(node), false});
      stack.push_back({bdd_low(node), false});
      continue;
    }
    const auto child = [&](int c) { return c == 0 ? -1 : c == 1 ? -2 : index.at(c); };
    index[node] = static_cast<int>(variable_.size());
    variable_.push_back(original[bdd_var(node)]);
    low_.push_back(child(bdd_low(node)));
    high_.push_back(child(bdd_high(node)));
  }
}

CutSetBdd::~CutSetBdd() = default;

std::vector<double> CutSetBdd::Values(const std::vector<double>& q) const {
  if (static_cast<int>(q.size()) != thrusters_) {
    throw std::invalid_argument("CutSetBdd: one probability per thruster");
  }
  std::vector<double> values(variable_.size());
  for (std::size_t k = 0; k < variable_.size(); ++k) {
    const double qv = q[variable_[k]];
    values[k] = (1.0 - qv) * Child(values, low_[k]) + qv * Child(values, high_[k]);
  }
  return values;
}

double CutSetBdd::failure_probability(const std::vector<double>& q) const {
  if (variable_.empty()) return constant_true_ ? 1.0 : 0.0;
  return Values(q).back();
}

std::vector<double> CutSetBdd::failure_gradient(const std::vector<double>& q) const {
  std::vector<double> gradient(thrusters_, 0.0);
  if (variable_.empty()) return gradient;
  const std::vector<double> values = Values(q);
  std::vector<double> adjoint(variable_.size(), 0.0);
  adjoint.back() = 1.0;
  for (std::size_t k = variable_.size(); k-- > 0;) {
    const double a = adjoint[k];
    if (a == 0.0) continue;
    const double qv = q[variable_[k]];
    gradient[variable_[k]] += a * (Child(values, high_[k]) - Child(values, low_[k]));
    if (low_[k] >= 0) adjoint[low_[k]] += a * (1.0 - qv);
    if (high_[k] >= 0) adjoint[high_[k]] += a * qv;
  }
  return gradient;
}

}  // namespace thrustspace::reliability
