#include "geom/event_audit.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

#include "geom/attainable_set.h"
#include "geom/input_error.h"
#include "geom/internal/side_tables.h"
#include "geom/redundancy.h"

namespace thrustspace::geom {
namespace {

using internal::FixedPoint;

// A thruster's state; a combination raises each thruster to the strongest state its events give.
enum State : uint8_t { kNominal = 0, kDegraded = 1, kStuck = 2, kOff = 3 };

// More candidates for the exact sizing than this are cut (they all lie within 1e-9 of the worst).
constexpr std::size_t kMaxSizingCandidates = 100000;

uint64_t Choose(uint64_t n, uint64_t k) {
  if (k > n) return 0;
  uint64_t c = 1;
  for (uint64_t i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

std::vector<int> Inhibited(const Layout& layout, const EventAuditOptions& options) {
  return options.mode ? layout.modes.at(*options.mode).inhibited : std::vector<int>{};
}

// Everything combinations share: rows per thruster state, the base (inhibited thrusters off),
// the closed-form volume terms.
struct Model {
  int n = 0;
  int sides = 0;
  bool full_rank = false;
  FixedPoint scale;
  double largest = 0.0;  // bound on every |support| (the fixed point's range)
  // Support change nominal -> state, [i * sides + s]; stuck and degraded only when some event
  // needs them.
  std::vector<int64_t> off_row, stuck_row, degraded_row;
  std::vector<int32_t> push;  // 1 when thruster i pushes strictly to side s
  std::vector<int64_t> base_support;
  std::vector<int32_t> base_count;
  std::vector<uint8_t> base_state;  // kOff for inhibited thrusters
  double nominal_radius = 0.0;
  // Volume: t3 packed over i < j < k, t2 [i * n + j], t1 [i], v0, over live (not inhibited)
  // thrusters; fraction: degraded_fraction (0 when none).
  std::vector<double> t3, t2, t1, fraction;
  double v0 = 0.0;
  std::vector<int> isolating;    // the isolating group per thruster, -1
  std::vector<uint64_t> c2, c3;  // C(x, 2), C(x, 3)

  const int64_t* Row(int i, int state) const {
    const std::size_t at = static_cast<std::size_t>(i) * sides;
    switch (state) {
      case kOff:
        return off_row.data() + at;
      case kStuck:
        return stuck_row.data() + at;
      case kDegraded:
        return degraded_row.data() + at;
      default:
        return nullptr;
    }
  }
  const int32_t* Push(int i) const { return push.data() + static_cast<std::size_t>(i) * sides; }
  double T3(int i, int j, int k) const {  // i < j < k
    return t3[c3[k] + c2[j] + i];
  }
};

Model BuildModel(const Layout& layout, const EventAuditOptions& options,
                 const std::vector<FailureEvent>& events) {
  Model m;
  m.n = layout.size();
  const int n = m.n;
  const internal::SideTables tables = internal::side_tables(layout, options.space, 1.0);
  m.full_rank = tables.rank == 3;
  m.sides = tables.sides;
  const int sides = m.sides;
  bool any_stuck = false, any_degraded = false;
  for (const FailureEvent& e : events) {
    if (e.kind != FailureEvent::Kind::kThruster) continue;
    any_stuck = any_stuck || e.mode == FailureMode::kOn;
    any_degraded = any_degraded || e.mode == FailureMode::kDegraded;
  }
  m.fraction.assign(n, 0.0);
  for (int i = 0; i < n; ++i) m.fraction[i] = layout.thrusters[i].degraded_fraction.value_or(0.0);

  // Double values first, then one fixed point for all.
  std::vector<double> share(static_cast<std::size_t>(n) * sides), stuck;
  if (any_stuck) stuck.resize(share.size());
  m.push.assign(share.size(), 0);
  std::vector<double> bound(sides, 0.0);
  for (int s = 0; s < sides; ++s) {
    for (int i = 0; i < n; ++i) {
      const double along = tables.projection[static_cast<std::size_t>(s) * n + i];
      const std::size_t at = static_cast<std::size_t>(i) * sides + s;
      if (along == 0.0) continue;
      const Thruster& t = layout.thrusters[i];
      const double reach = along > 0 ? t.max_thrust_N : -t.min_thrust_N;
      share[at] = reach * std::abs(along);
      m.push[at] = reach > 0.0 ? 1 : 0;
      double b = share[at];
      if (any_stuck) {
        stuck[at] = t.max_thrust_N * along;
        b = std::max(b, std::abs(stuck[at]));
      }
      bound[s] += b;
    }
  }
  for (double b : bound) m.largest = std::max(m.largest, b);
  m.scale = FixedPoint::For(m.largest);
  m.off_row.resize(share.size());
  for (std::size_t k = 0; k < share.size(); ++k) m.off_row[k] = -m.scale.Of(share[k]);
  if (any_stuck) {
    m.stuck_row.resize(share.size());
    for (std::size_t k = 0; k < share.size(); ++k)
      m.stuck_row[k] = m.scale.Of(stuck[k]) + m.off_row[k];
  }
  if (any_degraded) {
    m.degraded_row.resize(share.size());
    for (int i = 0; i < n; ++i) {
      for (int s = 0; s < sides; ++s) {
        const std::size_t at = static_cast<std::size_t>(i) * sides + s;
        m.degraded_row[at] = m.scale.Of(m.fraction[i] * share[at]) + m.off_row[at];
      }
    }
  }

  m.base_state.assign(n, kNominal);
  for (int i : Inhibited(layout, options)) m.base_state[i] = kOff;
  m.base_support.assign(sides, 0);
  m.base_count.assign(sides, 0);
  for (int i = 0; i < n; ++i) {
    if (m.base_state[i] == kOff) continue;
    const std::size_t at = static_cast<std::size_t>(i) * sides;
    for (int s = 0; s < sides; ++s) {
      m.base_support[s] -= m.off_row[at + s];
      m.base_count[s] += m.push[at + s];
    }
  }
  int64_t least = INT64_MAX;
  int32_t least_count = INT32_MAX;
  for (int s = 0; s < sides; ++s) {
    least = std::min(least, m.base_support[s]);
    least_count = std::min(least_count, m.base_count[s]);
  }
  m.nominal_radius = m.full_rank && least_count >= 1 ? m.scale.Value(least) : 0.0;

  // Closed-form volume, sum over triples of |det| w_i w_j w_k.
  m.c2.resize(n + 1);
  m.c3.resize(n + 1);
  for (int x = 0; x <= n; ++x) {
    m.c2[x] = Choose(x, 2);
    m.c3[x] = Choose(x, 3);
  }
  m.t3.assign(m.c3[n], 0.0);
  m.t2.assign(static_cast<std::size_t>(n) * n, 0.0);
  m.t1.assign(n, 0.0);
  std::vector<double> width(n);
  for (int i = 0; i < n; ++i) {
    width[i] = layout.thrusters[i].max_thrust_N - layout.thrusters[i].min_thrust_N;
  }
  for (int k = 2; k < n; ++k) {
    for (int j = 1; j < k; ++j) {
      for (int i = 0; i < j; ++i) {
        const double det = internal::triple_determinant(tables, i, j, k);
        if (det == 0.0) continue;
        const double term = det * width[i] * width[j] * width[k];
        m.t3[m.c3[k] + m.c2[j] + i] = term;
        if (m.base_state[i] == kOff || m.base_state[j] == kOff || m.base_state[k] == kOff) continue;
        m.v0 += term;
        m.t1[i] += term;
        m.t1[j] += term;
        m.t1[k] += term;
        m.t2[static_cast<std::size_t>(i) * n + j] += term;
        m.t2[static_cast<std::size_t>(j) * n + i] += term;
        m.t2[static_cast<std::size_t>(i) * n + k] += term;
        m.t2[static_cast<std::size_t>(k) * n + i] += term;
        m.t2[static_cast<std::size_t>(j) * n + k] += term;
        m.t2[static_cast<std::size_t>(k) * n + j] += term;
      }
    }
  }
  m.isolating.assign(n, -1);
  if (options.isolation) {
    for (int i = 0; i < n; ++i) m.isolating[i] = isolating_group(layout, i);
  }
  return m;
}

// The supports and weak-side counts of one state of the thrusters.
struct Frame {
  std::vector<int64_t> support;
  std::vector<int32_t> count;
};

struct Scan {
  int64_t support = INT64_MAX;
  int32_t count = INT32_MAX;
};

Scan ScanFrame(const Frame& f) {
  Scan out;
  const std::size_t sides = f.support.size();
  for (std::size_t s = 0; s < sides; ++s) out.support = std::min(out.support, f.support[s]);
  for (std::size_t s = 0; s < sides; ++s) out.count = std::min(out.count, f.count[s]);
  return out;
}

// What one combination's best response leaves.
struct Outcome {
  Scan scan;
  bool stuck = false;  // some thruster stuck on (the set is shifted)
  double volume = 0.0;
  std::vector<int> isolated;  // groups closed
};

// A task: one size and the combinations' largest event (and, for a task split for balance, their
// second largest), so that tasks in order give the combinations by size, then in colexicographic
// order (by largest event, then the next largest, ...: for thruster events alone, by increasing
// failure mask as in geom/audit.h). A run of consecutive records, the unit of parts and threads.
struct Task {
  int size = 0;
  int last = -1;
  int second = -1;  // >= 0: only the combinations whose second largest event this is
};

// Tasks for every combination of at most max_events of `count` events; a task of three or more
// events estimated at more than 1/64 of all combinations is split by its second largest event (so
// that parts and threads cost about the same). `weights`: each task's estimated combinations
// (ignoring that two modes of one thruster never combine), plus 1 for the task itself.
std::vector<Task> PlanTasks(int count, int max_events, std::vector<double>* weights = nullptr) {
  std::vector<Task> tasks{{0, -1, -1}};
  double total = 1.0;
  for (int k = 1; k <= max_events; ++k) total += static_cast<double>(Choose(count, k));
  if (weights) weights->assign(1, 2.0);
  for (int k = 1; k <= max_events; ++k) {
    for (int e = k - 1; e < count; ++e) {
      const double w = static_cast<double>(Choose(e, k - 1));
      if (k >= 3 && w > total / 64.0) {
        for (int second = k - 2; second < e; ++second) {
          tasks.push_back({k, e, second});
          if (weights) weights->push_back(static_cast<double>(Choose(second, k - 2)) + 1.0);
        }
      } else {
        tasks.push_back({k, e, -1});
        if (weights) weights->push_back(w + 1.0);
      }
    }
  }
  return tasks;
}

struct TaskOut {
  std::vector<EventRecord> records;
  uint64_t combinations = 0, active = 0, covered = 0, fallbacks = 0;
  bool has_worst = false;
  EventRecord worst;
  double smallest_volume = HUGE_VAL;
  double least_radius = HUGE_VAL;                          // sizing candidates
  std::vector<std::pair<double, EventRecord>> candidates;  // within 1e-9 of least_radius
  std::exception_ptr error;
  bool done = false;
};

struct PassRequest {
  int max_events = 0;
  std::optional<double> sphere;
  bool keep_records = false;
  bool candidates = false;
};

class Auditor {
 public:
  Auditor(const Layout& layout, const EventAuditOptions& options,
          const std::vector<FailureEvent>& events)
      : layout_(layout),
        options_(options),
        events_(events),
        model_(BuildModel(layout, options, events)) {
    // Per event: the thrusters it touches and the state it gives them.
    for (const FailureEvent& e : events_) {
      std::vector<std::pair<int, uint8_t>> touch;
      if (e.kind == FailureEvent::Kind::kGroup) {
        for (int i : layout.failure_groups[e.index].thrusters) touch.emplace_back(i, kOff);
      } else {
        touch.emplace_back(e.index, e.mode == FailureMode::kOff  ? kOff
                                    : e.mode == FailureMode::kOn ? kStuck
                                                                 : kDegraded);
      }
      touches_.push_back(std::move(touch));
      own_.push_back(e.kind == FailureEvent::Kind::kThruster ? e.index : -1);
    }
  }

  const Model& model() const { return model_; }

  // The tasks' combinations (of sizes at most request.max_events), task by task, emitted in
  // order. False when cancelled before every task was emitted.
  bool Run(const PassRequest& request, const std::vector<Task>& all,
           const std::function<void(TaskOut&)>& emit) const {
    std::vector<Task> tasks;
    for (const Task& t : all) {
      if (t.size <= request.max_events) tasks.push_back(t);
    }
    std::vector<TaskOut> outs(tasks.size());
    std::mutex mutex;
    std::condition_variable ready;
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    const int threads =
        std::max(1, options_.threads > 0 ? options_.threads
                                         : static_cast<int>(std::thread::hardware_concurrency()));
    const auto work = [&] {
      Worker worker(*this, request);
      while (!stop.load()) {
        const std::size_t t = next.fetch_add(1);
        if (t >= tasks.size()) break;
        TaskOut out;
        try {
          worker.RunTask(tasks[t], out);
        } catch (...) {
          out.error = std::current_exception();
          stop = true;
        }
        if (options_.cancel && options_.cancel->load()) stop = true;
        std::lock_guard<std::mutex> lock(mutex);
        out.done = true;
        outs[t] = std::move(out);
        ready.notify_all();
      }
      std::lock_guard<std::mutex> lock(mutex);
      ready.notify_all();
    };
    std::vector<std::thread> pool;
    for (int w = 0; w < threads; ++w) pool.emplace_back(work);
    std::exception_ptr error;
    std::size_t emitted = 0;
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      std::unique_lock<std::mutex> lock(mutex);
      // With stop set, a task nobody took is never done.
      ready.wait(lock, [&] { return outs[t].done || (stop.load() && t >= next.load()); });
      if (!outs[t].done) break;
      lock.unlock();
      if (outs[t].error) {
        error = outs[t].error;
        break;
      }
      emit(outs[t]);
      outs[t].records.clear();
      outs[t].records.shrink_to_fit();
      ++emitted;
    }
    stop = true;
    for (std::thread& w : pool) w.join();
    if (error) std::rethrow_exception(error);
    return emitted == tasks.size() && !(options_.cancel && options_.cancel->load());
  }

 private:
  class Worker {
   public:
    Worker(const Auditor& a, const PassRequest& request)
        : a_(a), m_(a.model_), request_(request), state_(m_.base_state), own_count_(m_.n, 0) {
      frames_.resize(request.max_events + 2);
      for (Frame& f : frames_) {
        f.support.resize(m_.sides);
        f.count.resize(m_.sides);
      }
    }

    void RunTask(const Task& task, TaskOut& out) {
      Frame& base = frames_[0];
      base.support = m_.base_support;
      base.count = m_.base_count;
      combo_.clear();
      if (task.size == 0) {
        Finish(base, out);
        return;
      }
      Push(task.last);
      Frame& f = frames_[1];
      Copy(base, f);
      ApplyChanges(f);
      if (task.second >= 0) {
        // A split task: its second largest event fixed too (none when it is another mode of the
        // largest event's thruster).
        const int own = a_.own_[task.second];
        if (own < 0 || own_count_[own] == 0) {
          Push(task.second);
          Frame& g = frames_[2];
          Copy(f, g);
          ApplyChanges(g);
          if (task.size == 2) {
            Finish(g, out);
          } else {
            Grow(2, task.size - 2, out);
          }
          Pop();
        }
      } else if (task.size == 1) {
        Finish(f, out);
      } else {
        Grow(1, task.size - 1, out);
      }
      Pop();
    }

   private:
    // frames_[depth] holds combo_'s state; add `remaining` more events.
    void Grow(int depth, int remaining, TaskOut& out) {
      const Frame& parent = frames_[depth];
      // combo_ is decreasing: the next event lies below the last one added.
      for (int e = remaining - 1; e < combo_.back(); ++e) {
        if (a_.own_[e] >= 0 && own_count_[a_.own_[e]] > 0) continue;  // two modes of a thruster
        if (options().cancel && options().cancel->load()) return;
        Push(e);
        Frame& child = frames_[depth + 1];
        if (remaining == 1 && changes_.size() <= 1 && !NeedsResponses()) {
          // The last event: scan the parent plus one row without materialising.
          Scan scan = changes_.empty() ? ScanFrame(parent) : FusedScan(parent, changes_[0]);
          FinishScan(scan, out);
        } else {
          Copy(parent, child);
          ApplyChanges(child);
          if (remaining == 1) {
            Finish(child, out);
          } else {
            Grow(depth + 1, remaining - 1, out);
          }
        }
        Pop();
      }
    }

    const EventAuditOptions& options() const { return a_.options_; }

    struct Change {
      int thruster;
      uint8_t from, to;
    };

    // Adds event e to the combination, recording the state changes it makes.
    void Push(int e) {
      combo_.push_back(e);
      if (a_.own_[e] >= 0) ++own_count_[a_.own_[e]];
      changes_.clear();
      for (const auto& [i, to] : a_.touches_[e]) {
        if (state_[i] >= to) continue;
        changes_.push_back({i, state_[i], to});
        undo_.push_back({i, state_[i], to});
        state_[i] = to;
      }
      undo_sizes_.push_back(changes_.size());
    }
    void Pop() {
      const int e = combo_.back();
      combo_.pop_back();
      if (a_.own_[e] >= 0) --own_count_[a_.own_[e]];
      std::size_t k = undo_sizes_.back();
      undo_sizes_.pop_back();
      for (; k > 0; --k) {
        state_[undo_.back().thruster] = undo_.back().from;
        undo_.pop_back();
      }
    }

    void Copy(const Frame& from, Frame& to) const {
      std::copy(from.support.begin(), from.support.end(), to.support.begin());
      std::copy(from.count.begin(), from.count.end(), to.count.begin());
    }
    void Apply(Frame& f, const Change& c) const {
      const int sides = m_.sides;
      if (const int64_t* r = m_.Row(c.thruster, c.from)) {
        for (int s = 0; s < sides; ++s) f.support[s] -= r[s];
      }
      const int64_t* r = m_.Row(c.thruster, c.to);
      for (int s = 0; s < sides; ++s) f.support[s] += r[s];
      // Counts: off and stuck leave the weak sides, degraded keeps them.
      const bool was_in = c.from <= kDegraded, is_in = c.to <= kDegraded;
      if (was_in != is_in) {
        const int32_t* p = m_.Push(c.thruster);
        for (int s = 0; s < sides; ++s) f.count[s] -= p[s];
      }
    }
    void ApplyChanges(Frame& f) const {
      for (const Change& c : changes_) Apply(f, c);
    }
    Scan FusedScan(const Frame& parent, const Change& c) const {
      // Only nominal -> state changes take this path when `from` is nominal; otherwise two rows.
      Scan out;
      const int sides = m_.sides;
      const int64_t* add = m_.Row(c.thruster, c.to);
      const int64_t* sub = m_.Row(c.thruster, c.from);
      for (int s = 0; s < sides; ++s) {
        out.support =
            std::min(out.support, parent.support[s] + add[s] - (sub ? sub[s] : int64_t{0}));
      }
      const bool was_in = c.from <= kDegraded, is_in = c.to <= kDegraded;
      if (was_in != is_in) {
        const int32_t* p = m_.Push(c.thruster);
        for (int s = 0; s < sides; ++s) out.count = std::min(out.count, parent.count[s] - p[s]);
      } else {
        for (int s = 0; s < sides; ++s) out.count = std::min(out.count, parent.count[s]);
      }
      return out;
    }

    // Isolable stuck thrusters: their groups (distinct, increasing).
    std::vector<int> IsolableGroups() const {
      std::vector<int> groups;
      for (const Change& c : undo_) {
        if (state_[c.thruster] != kStuck) continue;
        const int g = m_.isolating[c.thruster];
        if (g >= 0 && std::find(groups.begin(), groups.end(), g) == groups.end())
          groups.push_back(g);
      }
      std::sort(groups.begin(), groups.end());
      return groups;
    }
    bool NeedsResponses() const {
      for (const Change& c : undo_) {
        if (state_[c.thruster] == kStuck && m_.isolating[c.thruster] >= 0) return true;
      }
      return false;
    }
    bool AnyStuck() const {
      for (const Change& c : undo_) {
        if (state_[c.thruster] == kStuck) return true;
      }
      return false;
    }

    // The closed-form volume of the thrusters' current states (inclusion-exclusion over the
    // changed ones: g = 1 off or stuck, 1 - f degraded).
    double Volume() const {
      touched_.clear();
      for (const Change& c : undo_) {
        if (state_[c.thruster] == kNominal || m_.base_state[c.thruster] == kOff) continue;
        touched_.push_back(c.thruster);
      }
      std::sort(touched_.begin(), touched_.end());
      touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
      const std::size_t c = touched_.size();
      g_.resize(c);
      for (std::size_t a = 0; a < c; ++a) {
        const int i = touched_[a];
        g_[a] = state_[i] == kDegraded ? 1.0 - m_.fraction[i] : 1.0;
      }
      double v = m_.v0;
      const int n = m_.n;
      for (std::size_t a = 0; a < c; ++a) {
        v -= g_[a] * m_.t1[touched_[a]];
        for (std::size_t b = a + 1; b < c; ++b) {
          v += g_[a] * g_[b] * m_.t2[static_cast<std::size_t>(touched_[a]) * n + touched_[b]];
          for (std::size_t d = b + 1; d < c; ++d) {
            v -= g_[a] * g_[b] * g_[d] * m_.T3(touched_[a], touched_[b], touched_[d]);
          }
        }
      }
      return std::max(v, 0.0);
    }

    // Closes the groups of `close` on the current state (temporarily).
    void CloseGroups(const std::vector<int>& close, Frame& f) {
      for (int g : close) {
        for (int i : a_.layout_.failure_groups[g].thrusters) {
          if (state_[i] == kOff) continue;
          const Change c{i, state_[i], kOff};
          Apply(f, c);
          undo_.push_back(c);
          state_[i] = kOff;
          ++closed_;
        }
      }
    }
    void ReopenGroups() {
      for (; closed_ > 0; --closed_) {
        state_[undo_.back().thruster] = undo_.back().from;
        undo_.pop_back();
      }
    }

    void FinishScan(const Scan& scan, TaskOut& out) {
      Outcome o;
      o.scan = scan;
      o.stuck = AnyStuck();
      o.volume = Volume();
      Record(o, nullptr, out);
    }

    void Finish(const Frame& f, TaskOut& out) {
      Outcome best;
      best.scan = ScanFrame(f);
      best.stuck = AnyStuck();
      best.volume = Volume();
      const std::vector<int> groups = NeedsResponses() ? IsolableGroups() : std::vector<int>{};
      std::vector<Outcome> others;
      for (uint32_t pick = 1; pick < (uint32_t{1} << groups.size()); ++pick) {
        std::vector<int> close;
        for (std::size_t b = 0; b < groups.size(); ++b) {
          if ((pick >> b) & 1) close.push_back(groups[b]);
        }
        Frame& scratch = frames_.back();
        Copy(f, scratch);
        CloseGroups(close, scratch);
        Outcome o;
        o.scan = ScanFrame(scratch);
        o.stuck = AnyStuck();
        o.volume = Volume();
        o.isolated = close;
        ReopenGroups();
        others.push_back(std::move(o));
      }
      Record(best, others.empty() ? nullptr : &others, out);
    }

    // Radius, activity and coverage of an outcome; false when a decision is within the rounding
    // of a threshold (the exact path decides).
    struct Decided {
      bool active = false;
      int redundancy = -1;
      double radius = 0.0;
      std::optional<bool> covered;
      bool sure = true;
    };
    Decided Decide(const Outcome& o) const {
      Decided d;
      const double eps = 1e-12 * std::max(m_.largest, request_.sphere.value_or(0.0));
      d.redundancy = m_.full_rank ? o.scan.count - 1 : -1;
      const double least = m_.scale.Value(o.scan.support);
      if (!m_.full_rank) {
        d.active = false;
      } else if (o.stuck) {
        if (std::abs(least) <= eps) d.sure = false;
        d.active = least > 0.0;
      } else {
        d.active = o.scan.count >= 1;
      }
      d.radius = d.active ? least : 0.0;
      if (request_.sphere) {
        const double r = *request_.sphere;
        if (d.active && std::abs(d.radius - r) <= eps) d.sure = false;
        d.covered = d.active && d.radius >= r;
      }
      return d;
    }

    void Record(const Outcome& first, const std::vector<Outcome>* others, TaskOut& out) {
      ++out.combinations;
      EventRecord r;
      r.events.assign(combo_.rbegin(), combo_.rend());
      const Decided unisolated = Decide(first);
      Decided best = unisolated;
      bool sure = best.sure;
      const Outcome* chosen = &first;
      bool active = best.active;
      std::optional<bool> covered = best.covered;
      if (others) {
        for (const Outcome& o : *others) {
          const Decided d = Decide(o);
          sure = sure && d.sure;
          active = active || d.active;
          if (covered) covered = *covered || d.covered.value_or(false);
          if (d.radius > best.radius) {
            best = d;
            chosen = &o;
          }
        }
      }
      if (!sure) {
        r = exact_event_record(a_.layout_, ProbeOptions(), a_.events_, r.events);
        ++out.fallbacks;
      } else {
        r.active = active;
        r.redundancy_level = best.redundancy;
        r.ams_volume = chosen->volume;
        r.inscribed_radius = best.radius;
        r.covered = covered;
        r.isolated = chosen->isolated;
        if (!r.isolated.empty()) r.unisolated_radius = unisolated.radius;
      }
      if (r.active) ++out.active;
      if (r.covered.value_or(false)) ++out.covered;
      out.smallest_volume = std::min(out.smallest_volume, r.ams_volume);
      if (!out.has_worst || r.inscribed_radius < out.worst.inscribed_radius) {
        out.worst = r;
        out.has_worst = true;
      }
      if (request_.candidates) {
        if (r.inscribed_radius < out.least_radius) {
          out.least_radius = r.inscribed_radius;
          std::erase_if(out.candidates,
                        [&](const auto& c) { return c.first > out.least_radius * (1 + 1e-9); });
        }
        if (r.inscribed_radius <= out.least_radius * (1 + 1e-9) &&
            out.candidates.size() < kMaxSizingCandidates) {
          out.candidates.emplace_back(r.inscribed_radius, r);
        }
      }
      if (request_.keep_records) out.records.push_back(std::move(r));
    }

    EventAuditOptions ProbeOptions() const {
      EventAuditOptions o;
      o.space = options().space;
      o.sphere_radius = request_.sphere;
      o.mode = options().mode;
      o.isolation = options().isolation;
      return o;
    }

    const Auditor& a_;
    const Model& m_;
    const PassRequest& request_;
    std::vector<uint8_t> state_;
    std::vector<int> own_count_;
    std::vector<int> combo_;
    std::vector<Change> changes_, undo_;
    std::vector<std::size_t> undo_sizes_;
    std::vector<Frame> frames_;
    int closed_ = 0;
    mutable std::vector<int> touched_;
    mutable std::vector<double> g_;
  };

  const Layout& layout_;
  const EventAuditOptions& options_;
  const std::vector<FailureEvent>& events_;
  Model model_;
  std::vector<std::vector<std::pair<int, uint8_t>>> touches_;
  std::vector<int> own_;
};

void CheckOptions(const Layout& layout, const EventAuditOptions& options,
                  const std::vector<FailureEvent>& events) {
  if (options.space == Space::kWrench) {
    throw InputError("EventAuditOptions::space", "", "torque or force (an event audit is 3-D)",
                     "wrench");
  }
  if (!has_space(layout, options.space)) {
    throw InputError(layout.source, "thrusters", "force directions for a force-space audit",
                     "a thruster without one");
  }
  if (layout.size() > kMaxEventAuditThrusters) {
    throw InputError(
        layout.source, "thrusters",
        "at most " + std::to_string(kMaxEventAuditThrusters) + " thrusters for an event audit",
        std::to_string(layout.size()));
  }
  if (options.max_events < 0) {
    throw InputError("EventAuditOptions::max_events", "", "a number of events >= 0",
                     std::to_string(options.max_events));
  }
  if (options.mode &&
      (*options.mode < 0 || *options.mode >= static_cast<int>(layout.modes.size()))) {
    throw InputError("EventAuditOptions::mode", "", "an index into the layout's modes",
                     std::to_string(*options.mode));
  }
  if (static_cast<int>(events.size()) > kMaxEventAuditEvents) {
    throw InputError(layout.source, "",
                     "at most " + std::to_string(kMaxEventAuditEvents) + " failure events",
                     std::to_string(events.size()));
  }
  if (options.tolerate && *options.tolerate < 0) {
    throw InputError("EventAuditOptions::tolerate", "", "a number of events >= 0",
                     std::to_string(*options.tolerate));
  }
  if (options.sphere_radius &&
      !(*options.sphere_radius > 0.0 && std::isfinite(*options.sphere_radius))) {
    throw InputError("EventAuditOptions::sphere_radius", "", "a radius > 0",
                     std::to_string(*options.sphere_radius));
  }
  for (int i = 0; i < layout.size(); ++i) {
    if (layout.thrusters[i].min_thrust_N > 0.0) {
      throw InputError(layout.source, "thrusters[" + std::to_string(i) + "].min_thrust_N",
                       "min_thrust_N <= 0 for an audit (zero thrust must be attainable)",
                       std::to_string(layout.thrusters[i].min_thrust_N));
    }
  }
}

double EstimatedSeconds(double combinations, int thrusters) {
  // About 2 n^2 sides, 1 ns per side and combination, plus the record.
  return combinations * (2e-9 * thrusters * thrusters + 2e-7);
}

}  // namespace

std::vector<std::string> combination_names(const Layout& layout,
                                           const std::vector<FailureEvent>& events,
                                           const std::vector<int>& combination) {
  std::vector<std::string> out;
  for (int k : combination) out.push_back(event_name(layout, events.at(k)));
  return out;
}

std::vector<uint64_t> event_combination_counts(const std::vector<FailureEvent>& events,
                                               int max_events) {
  // Generating function: prod over thrusters (1 + m_i x) prod over groups (1 + x), truncated.
  std::vector<int> modes;  // per thruster with events: how many
  std::vector<int> index_of;
  int groups = 0;
  for (const FailureEvent& e : events) {
    if (e.kind == FailureEvent::Kind::kGroup) {
      ++groups;
      continue;
    }
    if (e.index >= static_cast<int>(index_of.size())) index_of.resize(e.index + 1, -1);
    if (index_of[e.index] < 0) {
      index_of[e.index] = static_cast<int>(modes.size());
      modes.push_back(0);
    }
    ++modes[index_of[e.index]];
  }
  std::vector<uint64_t> c(max_events + 1, 0);
  c[0] = 1;
  const auto multiply = [&](int m) {
    for (int k = max_events; k >= 1; --k) c[k] += c[k - 1] * static_cast<uint64_t>(m);
  };
  for (int m : modes) multiply(m);
  for (int g = 0; g < groups; ++g) multiply(1);
  return c;
}

EventRecord exact_event_record(const Layout& layout, const EventAuditOptions& options,
                               const std::vector<FailureEvent>& events,
                               const std::vector<int>& combination) {
  const std::vector<int> inhibited = Inhibited(layout, options);
  std::vector<FailureEvent> chosen;
  for (int k : combination) chosen.push_back(events.at(k));
  const FailureEffect effect = failure_effect(layout, chosen, inhibited);
  std::vector<int> groups;
  if (options.isolation) {
    for (int i : effect.stuck_on) {
      const int g = isolating_group(layout, i);
      if (g >= 0 && std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
    }
  }
  std::sort(groups.begin(), groups.end());
  EventRecord best;
  best.events = combination;
  bool active = false;
  std::optional<bool> covered;
  double unisolated = 0.0;
  for (uint32_t pick = 0; pick < (uint32_t{1} << groups.size()); ++pick) {
    std::vector<FailureEvent> with = chosen;
    std::vector<int> close;
    for (std::size_t b = 0; b < groups.size(); ++b) {
      if (!((pick >> b) & 1)) continue;
      close.push_back(groups[b]);
      with.push_back({FailureEvent::Kind::kGroup, groups[b], FailureMode::kOff});
    }
    const FailureEffect e = failure_effect(layout, with, inhibited);
    AttainableSetOptions set;
    set.space = options.space;
    set.sphere_radius = options.sphere_radius;
    set.vertices = false;
    const AttainableSet ams = effect_attainable_set(layout, e, set);
    active = active || ams.origin_interior;
    if (options.sphere_radius)
      covered = covered.value_or(false) || ams.sphere_covered.value_or(false);
    if (pick == 0) unisolated = ams.inscribed_radius;
    if (pick == 0 || ams.inscribed_radius > best.inscribed_radius) {
      std::vector<int> controlled_out = e.failed;
      controlled_out.insert(controlled_out.end(), e.stuck_on.begin(), e.stuck_on.end());
      best.redundancy_level =
          redundancy(e.degraded.empty() ? layout : degraded_layout(layout, e.degraded),
                     options.space, controlled_out)
              .level;
      best.ams_volume = ams.volume;
      best.inscribed_radius = ams.inscribed_radius;
      best.isolated = close;
    }
  }
  best.active = active;
  best.covered = covered;
  if (!best.isolated.empty()) best.unisolated_radius = unisolated;
  return best;
}

std::string compare_event_records(const EventRecord& fast, const EventRecord& exact,
                                  double nominal_volume, double nominal_radius) {
  std::ostringstream out;
  if (fast.events != exact.events) out << "different combinations; ";
  if (fast.active != exact.active)
    out << "active " << fast.active << " vs " << exact.active << "; ";
  if (fast.covered != exact.covered) out << "covered differs; ";
  const double radius_tolerance = 1e-9 * std::max(nominal_radius, 1e-300);
  const bool tie = fast.unisolated_radius.value_or(fast.inscribed_radius) -
                       exact.unisolated_radius.value_or(exact.inscribed_radius) <=
                   radius_tolerance;
  if (fast.isolated != exact.isolated && !tie) out << "isolation response differs; ";
  if (fast.isolated == exact.isolated && fast.redundancy_level != exact.redundancy_level) {
    out << "redundancy level " << fast.redundancy_level << " vs " << exact.redundancy_level << "; ";
  }
  if (fast.isolated == exact.isolated &&
      std::abs(fast.ams_volume - exact.ams_volume) > 1e-9 * std::max(nominal_volume, 1e-300)) {
    out << "volume " << fast.ams_volume << " vs " << exact.ams_volume << "; ";
  }
  if (std::abs(fast.inscribed_radius - exact.inscribed_radius) > radius_tolerance) {
    out << "inscribed radius " << fast.inscribed_radius << " vs " << exact.inscribed_radius << "; ";
  }
  return out.str();
}

namespace {

// The events, inhibited thrusters and mode of an audit (checked).
EventAuditSummary Header(const Layout& layout, const EventAuditOptions& options) {
  EventAuditSummary summary;
  summary.thrusters = layout.size();
  summary.inhibited = Inhibited(layout, options);
  if (options.mode) summary.mode_id = layout.modes.at(*options.mode).id;
  summary.events = layout_failure_events(layout, summary.inhibited);
  CheckOptions(layout, options, summary.events);
  summary.max_events = options.max_events;
  summary.tolerate = std::min(options.max_events,
                              options.tolerate.value_or(layout.mission.fault_tolerance.value_or(
                                  layout.mission.redundancy_level.value_or(0))));
  summary.sphere_radius = options.sphere_radius;
  return summary;
}

// A summary's verdicts from its counts: fault tolerance, the required thrust from the sizing
// candidates, unvisited sizes' smallest volume 0.
void FinishSummary(EventAuditSummary& summary) {
  summary.part = false;
  const int sizes = static_cast<int>(summary.combinations_by_size.size());
  summary.combinations_checked = 0;
  for (uint64_t c : summary.combinations_by_size) summary.combinations_checked += c;
  const bool sizing = summary.sphere_radius.has_value();
  FaultTolerance& ft = summary.fault_tolerance;
  ft = FaultTolerance{};
  ft.by_sphere = sizing;
  ft.checked_up_to = summary.max_events;
  ft.level = summary.max_events;
  for (int k = 0; k < sizes; ++k) {
    const uint64_t kept = sizing ? (*summary.covered_by_size)[k] : summary.active_by_size[k];
    if (kept < summary.combinations_by_size[k]) {
      ft.level = k - 1;
      ft.counterexample = summary.worst_by_size[k].events;
      break;
    }
  }
  for (int k = 0; k < sizes; ++k) {
    if (summary.combinations_by_size[k] == 0) summary.smallest_volume_by_size[k] = 0.0;
  }
  summary.required_thrust_N.reset();
  if (summary.cancelled || !sizing || !(summary.least_sizing_radius > 0.0)) return;
  double worst = HUGE_VAL;
  for (const auto& [fast, exact] : summary.sizing_candidates) {
    if (fast <= summary.least_sizing_radius * (1 + 1e-9)) worst = std::min(worst, exact);
  }
  if (worst > 0.0 && std::isfinite(worst))
    summary.required_thrust_N = *summary.sphere_radius / worst;
}

}  // namespace

uint64_t event_audit_task_count(const Layout& layout, const EventAuditOptions& options) {
  const EventAuditSummary h = Header(layout, options);
  return PlanTasks(static_cast<int>(h.events.size()), options.max_events).size();
}

std::pair<uint64_t, uint64_t> event_audit_fraction_range(const Layout& layout,
                                                         const EventAuditOptions& options,
                                                         double from, double to) {
  if (!(0.0 <= from && from <= to && to <= 1.0)) {
    throw InputError("event_audit_fraction_range(from, to)", "", "0 <= from <= to <= 1",
                     std::to_string(from) + ", " + std::to_string(to));
  }
  const EventAuditSummary h = Header(layout, options);
  std::vector<double> weights;
  const std::vector<Task> tasks =
      PlanTasks(static_cast<int>(h.events.size()), options.max_events, &weights);
  double total = 0.0;
  for (double w : weights) total += w;
  // The first task whose preceding weight, plus half its own, reaches the fraction.
  const auto start = [&](double f) -> uint64_t {
    if (f <= 0.0) return 0;
    if (f >= 1.0) return tasks.size();
    const double goal = total * f;
    double before = 0.0;
    uint64_t t = 0;
    while (t < tasks.size() && before + 0.5 * weights[t] < goal) before += weights[t++];
    return t;
  };
  return {start(from), start(to)};
}

std::pair<uint64_t, uint64_t> event_audit_part_range(const Layout& layout,
                                                     const EventAuditOptions& options, int part,
                                                     int parts) {
  if (parts < 1 || part < 0 || part >= parts) {
    throw InputError("event_audit_part_range(part)", "", "0 <= part < parts",
                     std::to_string(part) + " of " + std::to_string(parts));
  }
  return event_audit_fraction_range(
      layout, options, static_cast<double>(part) / parts,
      part + 1 == parts ? 1.0 : static_cast<double>(part + 1) / parts);
}

EventAuditSummary event_audit(const Layout& layout, const EventAuditOptions& options) {
  EventAuditSummary summary = Header(layout, options);
  const std::vector<uint64_t> counts = event_combination_counts(summary.events, options.max_events);
  double total = 0.0;
  for (uint64_t c : counts) total += static_cast<double>(c);
  std::vector<double> weights;
  std::vector<Task> tasks =
      PlanTasks(static_cast<int>(summary.events.size()), options.max_events, &weights);
  if (options.task_range) {
    const auto [first, last] = *options.task_range;
    if (first > last || last > tasks.size()) {
      throw InputError("EventAuditOptions::task_range", "",
                       "a range within the " + std::to_string(tasks.size()) + " tasks",
                       "[" + std::to_string(first) + ", " + std::to_string(last) + ")");
    }
    double all = 0.0, share = 0.0;
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      all += weights[t];
      if (t >= first && t < last) share += weights[t];
    }
    total *= share / all;
    tasks = std::vector<Task>(tasks.begin() + static_cast<std::ptrdiff_t>(first),
                              tasks.begin() + static_cast<std::ptrdiff_t>(last));
  }
  if (!options.allow_long_runs && EstimatedSeconds(total, layout.size()) > 3600.0) {
    char found[160];
    std::snprintf(found, sizeof found,
                  "%.3g combinations of at most %d of %zu events, about %.2g hours", total,
                  options.max_events, summary.events.size(),
                  EstimatedSeconds(total, layout.size()) / 3600.0);
    throw InputError("EventAuditOptions::max_events", "",
                     "an audit estimated at most one hour (EventAuditOptions::allow_long_runs "
                     "runs it anyway)",
                     found);
  }
  const int sizes = options.max_events + 1;
  summary.combinations_by_size.assign(sizes, 0);
  summary.active_by_size.assign(sizes, 0);
  std::vector<uint64_t> covered(sizes, 0);
  summary.smallest_volume_by_size.assign(sizes, HUGE_VAL);
  summary.worst_by_size.assign(sizes, {});

  bool uniform = true;
  for (const Thruster& t : layout.thrusters) {
    uniform = uniform && t.max_thrust_N == layout.thrusters.front().max_thrust_N;
  }
  const bool sizing = options.sphere_radius.has_value();

  const Auditor auditor(layout, options, summary.events);
  PassRequest request;
  request.max_events = options.max_events;
  request.sphere = options.sphere_radius;
  request.keep_records = static_cast<bool>(options.on_records);
  request.candidates = sizing && uniform;
  uint64_t done = 0;
  std::vector<std::pair<double, EventRecord>> candidates;
  double least = HUGE_VAL;
  const auto take_candidates = [&](TaskOut& out, int size) {
    if (size > summary.tolerate) return;
    for (auto& c : out.candidates) {
      if (c.first < least) least = c.first;
      candidates.push_back(std::move(c));
    }
  };
  const bool complete = auditor.Run(request, tasks, [&](TaskOut& out) {
    const int size = out.has_worst ? static_cast<int>(out.worst.events.size()) : 0;
    if (out.combinations > 0) {
      const bool first = summary.combinations_by_size[size] == 0;
      summary.combinations_by_size[size] += out.combinations;
      summary.active_by_size[size] += out.active;
      covered[size] += out.covered;
      summary.smallest_volume_by_size[size] =
          std::min(summary.smallest_volume_by_size[size], out.smallest_volume);
      if (first || out.worst.inscribed_radius < summary.worst_by_size[size].inscribed_radius) {
        summary.worst_by_size[size] = out.worst;
      }
      summary.exact_fallbacks += out.fallbacks;
      if (request.candidates) take_candidates(out, size);
    }
    if (options.on_records && !out.records.empty()) options.on_records(out.records);
    done += out.combinations;
    if (options.on_progress) {
      options.on_progress(done, std::max<uint64_t>(done, static_cast<uint64_t>(total)));
    }
  });
  summary.cancelled = !complete;
  if (sizing) summary.covered_by_size = covered;
  summary.part = true;

  if (!summary.cancelled && sizing) {
    // Sizing: the least radius of at most `tolerate` events on the unit-thrust layout, and the
    // exact radius of every candidate within 1e-9 of it (the merge keeps those of the least).
    const Layout unit = unit_thrust_layout(layout);
    if (!uniform) {
      const Auditor sizer(unit, options, summary.events);
      PassRequest s;
      s.max_events = summary.tolerate;
      s.candidates = true;
      sizer.Run(s, tasks, [&](TaskOut& out) {
        const int size = out.has_worst ? static_cast<int>(out.worst.events.size()) : 0;
        take_candidates(out, size);
      });
    }
    summary.least_sizing_radius = least;
    if (least > 0.0) {
      EventAuditOptions probe;
      probe.space = options.space;
      probe.mode = options.mode;
      probe.isolation = options.isolation;
      for (const auto& [radius, record] : candidates) {
        if (radius > least * (1 + 1e-9)) continue;
        summary.sizing_candidates.emplace_back(
            radius,
            exact_event_record(unit, probe, summary.events, record.events).inscribed_radius);
      }
    }
  }
  if (options.task_range) return summary;
  return merge_event_audit_summaries({summary});
}

EventAuditSummary merge_event_audit_summaries(const std::vector<EventAuditSummary>& parts) {
  if (parts.empty()) {
    throw InputError("merge_event_audit_summaries(parts)", "", "at least one part", "none");
  }
  EventAuditSummary out = parts.front();
  const std::size_t sizes = out.combinations_by_size.size();
  for (std::size_t p = 1; p < parts.size(); ++p) {
    const EventAuditSummary& part = parts[p];
    if (part.thrusters != out.thrusters || part.events.size() != out.events.size() ||
        part.max_events != out.max_events || part.tolerate != out.tolerate ||
        part.sphere_radius != out.sphere_radius || part.combinations_by_size.size() != sizes ||
        part.covered_by_size.has_value() != out.covered_by_size.has_value()) {
      throw InputError("merge_event_audit_summaries(parts)", "[" + std::to_string(p) + "]",
                       "parts of one audit", "a part of another");
    }
    for (std::size_t k = 0; k < sizes; ++k) {
      const uint64_t c = part.combinations_by_size[k];
      if (c == 0) continue;
      if (out.combinations_by_size[k] == 0 ||
          part.worst_by_size[k].inscribed_radius < out.worst_by_size[k].inscribed_radius) {
        out.worst_by_size[k] = part.worst_by_size[k];
      }
      out.combinations_by_size[k] += c;
      out.active_by_size[k] += part.active_by_size[k];
      if (out.covered_by_size) (*out.covered_by_size)[k] += (*part.covered_by_size)[k];
      out.smallest_volume_by_size[k] =
          std::min(out.smallest_volume_by_size[k], part.smallest_volume_by_size[k]);
    }
    out.exact_fallbacks += part.exact_fallbacks;
    out.cancelled = out.cancelled || part.cancelled;
    out.least_sizing_radius = std::min(out.least_sizing_radius, part.least_sizing_radius);
    out.sizing_candidates.insert(out.sizing_candidates.end(), part.sizing_candidates.begin(),
                                 part.sizing_candidates.end());
  }
  // Only the candidates of the least radius matter.
  std::erase_if(out.sizing_candidates,
                [&](const auto& c) { return c.first > out.least_sizing_radius * (1 + 1e-9); });
  FinishSummary(out);
  return out;
}

}  // namespace thrustspace::geom
