// Attainable sets, redundancy, failure audits (whole or streamed) and reliability.

#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "geom/attainable_set.h"
#include "geom/audit.h"
#include "geom/input_error.h"
#include "geom/redundancy.h"
#include "python/src/bindings.h"
#include "reliability/layout_reliability.h"

namespace thrustspace::python {

// One audit record as a numpy structured array row (dtype thrustspace.AUDIT_RECORD_DTYPE).
struct AuditRow {
  uint64_t failed;  // bit i: thruster i failed
  int32_t failures;
  bool active;
  int32_t redundancy_level;
  double ams_volume;
  double inscribed_radius;
  int8_t covered;  // 1 covered, 0 not, -1 no sphere
};

}  // namespace thrustspace::python

namespace thrustspace::python {

namespace {

using SetPtr = std::shared_ptr<geom::AttainableSet>;

// The record dtype, registered on first use: the module imports without numpy (only the calls that
// return arrays need it).
py::dtype record_dtype() {
  static const bool registered = [] {
    PYBIND11_NUMPY_DTYPE(AuditRow, failed, failures, active, redundancy_level, ams_volume,
                         inscribed_radius, covered);
    return true;
  }();
  (void)registered;
  return py::dtype::of<AuditRow>();
}

AuditRow audit_row(const geom::SubsetRecord& r) {
  return {r.failed,
          r.failures,
          r.active,
          r.redundancy_level,
          r.ams_volume,
          r.inscribed_radius,
          static_cast<int8_t>(r.covered ? (*r.covered ? 1 : 0) : -1)};
}

py::array_t<AuditRow> rows_array(const std::vector<AuditRow>& rows) {
  record_dtype();
  py::array_t<AuditRow> out(static_cast<py::ssize_t>(rows.size()));
  if (!rows.empty()) std::memcpy(out.mutable_data(), rows.data(), rows.size() * sizeof(AuditRow));
  return out;
}

// Facet normals (F, D) and offsets (F,).
Eigen::MatrixXd facet_normals(const geom::AttainableSet& set) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(set.facets.size()), set.ambient_dimension);
  for (std::size_t k = 0; k < set.facets.size(); ++k)
    out.row(static_cast<Eigen::Index>(k)) = set.facets[k].normal.transpose();
  return out;
}

Eigen::VectorXd facet_offsets(const geom::AttainableSet& set) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(set.facets.size()));
  for (std::size_t k = 0; k < set.facets.size(); ++k)
    out(static_cast<Eigen::Index>(k)) = set.facets[k].offset;
  return out;
}

geom::AuditOptions audit_options(const geom::Layout& layout, const std::string& space,
                                 const std::optional<int>& max_failures,
                                 const std::optional<double>& sphere,
                                 const std::optional<int>& tolerate, int threads,
                                 double force_scale, const std::string& where) {
  geom::AuditOptions o;
  o.space = space_argument(space, where + "(space)");
  o.max_failures = max_failures;
  o.sphere_radius = sphere;
  o.tolerate = tolerate;
  o.threads = threads;
  o.force_scale_m = force_scale;
  (void)layout;
  return o;
}

struct RedundancyResult {
  geom::Redundancy r;
  LayoutPtr layout;
};

// The summary as an object with the C++ names.
struct AuditResult {
  geom::AuditSummary summary;
  py::object records = py::none();
  LayoutPtr layout;
};

// Streams an audit's records in batches: the audit runs on its own thread (no GIL), a bounded queue
// between it and the Python iterator; closing the iterator early cancels the audit.
class AuditStream {
 public:
  AuditStream(LayoutPtr layout, geom::AuditOptions options, std::size_t batch)
      : layout_(std::move(layout)), batch_(batch) {
    options.cancel = &cancel_;
    options.on_records = [this](const std::vector<geom::SubsetRecord>& records) { Push(records); };
    worker_ = std::thread([this, options] {
      try {
        summary_ = geom::audit(*layout_, options);
      } catch (...) {
        error_ = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (!pending_.empty()) queue_.push_back(std::move(pending_));
      finished_ = true;
      changed_.notify_all();
    });
  }
  ~AuditStream() { Close(); }
  AuditStream(const AuditStream&) = delete;
  AuditStream& operator=(const AuditStream&) = delete;

  py::array_t<AuditRow> Next() {
    if (closed_) throw py::stop_iteration();
    std::vector<AuditRow> rows;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return !queue_.empty() || finished_; });
      if (!queue_.empty()) {
        rows = std::move(queue_.front());
        queue_.pop_front();
        changed_.notify_all();
      }
    }
    if (rows.empty()) {
      Join();
      if (error_) std::rethrow_exception(error_);
      throw py::stop_iteration();
    }
    return rows_array(rows);
  }

  // Cancels the audit; the records not yet taken are dropped.
  void Close() {
    cancel_ = true;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      changed_.notify_all();
    }
    Join();
    closed_ = true;
    queue_.clear();
  }

  py::object Summary() {
    if (!joined_) {
      throw std::runtime_error(
          "AuditStream.summary: the audit is still running (iterate to the end first)");
    }
    if (error_) std::rethrow_exception(error_);
    return py::cast(AuditResult{summary_, py::none(), layout_});
  }

 private:
  void Push(const std::vector<geom::SubsetRecord>& records) {
    for (const geom::SubsetRecord& r : records) {
      pending_.push_back(audit_row(r));
      if (pending_.size() < batch_) continue;
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return queue_.size() < kMaxQueued || cancel_; });
      if (cancel_) return;
      queue_.push_back(std::move(pending_));
      pending_.clear();
      changed_.notify_all();
    }
  }
  void Join() {
    if (joined_) return;
    py::gil_scoped_release release;
    if (worker_.joinable()) worker_.join();
    joined_ = true;
  }

  static constexpr std::size_t kMaxQueued = 4;
  LayoutPtr layout_;
  std::size_t batch_;
  std::atomic<bool> cancel_{false};
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<AuditRow>> queue_;
  std::vector<AuditRow> pending_;  // the audit thread's batch being filled
  bool finished_ = false;
  bool joined_ = false;
  bool closed_ = false;
  std::exception_ptr error_;
  geom::AuditSummary summary_;
};

// The most records audit() returns as one array (about 5 GB); beyond, audit_records streams them.
constexpr double kMaxRecordArray = 134217728.0;

py::dict reliability_dict(const geom::Layout& layout, const reliability::LayoutReliability& r) {
  py::dict out;
  out["method"] = r.method;
  out["duration_s"] = r.duration_s;
  out["layout_reliability"] = r.layout_reliability;
  out["layout_unreliability"] = r.layout_unreliability;
  out["thruster_reliability"] = Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
      r.thruster_reliability.data(), static_cast<Eigen::Index>(r.thruster_reliability.size())));
  py::list cuts;
  for (const auto& cut : r.minimal_cut_sets) cuts.append(ids_of(layout, cut));
  out["minimal_cut_sets"] = cuts;
  out["bdd_nodes"] = r.bdd_nodes;
  out["active_states_by_failures"] =
      r.active_states_by_failures ? py::cast(*r.active_states_by_failures) : py::none();
  out["channel_closed_form"] =
      r.channel_closed_form ? py::cast(*r.channel_closed_form) : py::none();
  out["mttf_s"] = r.mttf_s;
  py::list importance;
  for (const auto& i : r.importance) {
    py::dict row;
    row["thruster"] = layout.thrusters[static_cast<std::size_t>(i.thruster)].id;
    row["birnbaum"] = i.birnbaum;
    importance.append(row);
  }
  out["importance"] = importance;
  out["over_events"] = r.over_events;
  py::list events;
  for (const auto& e : r.event_importance) {
    py::dict row;
    row["event"] = e.event;
    row["birnbaum"] = e.birnbaum;
    events.append(row);
  }
  out["event_importance"] = events;
  Eigen::MatrixXd curve(static_cast<Eigen::Index>(r.curve.size()), 2);
  for (std::size_t k = 0; k < r.curve.size(); ++k)
    curve.row(static_cast<Eigen::Index>(k)) << r.curve[k].first, r.curve[k].second;
  out["curve"] = curve;
  return out;
}

}  // namespace

void bind_geometry(py::module_& m) {
  m.def("_audit_record_dtype", &record_dtype,
        "thrustspace.AUDIT_RECORD_DTYPE (numpy imported on first use).");

  py::class_<geom::AttainableSet, SetPtr>(m, "AttainableSet", R"doc(
The exact attainable set of a layout minus failed thrusters: a zonotope in torque [N·m], force [N] or
wrench (scaled N·m) space. Facets satisfy normal . x <= offset.)doc")
      .def_property_readonly("space",
                             [](const geom::AttainableSet& s) { return geom::space_name(s.space); })
      .def_readonly("ambient_dimension", &geom::AttainableSet::ambient_dimension)
      .def_readonly("dimension", &geom::AttainableSet::dimension,
                    "Affine dimension (the rank of the live columns).")
      .def_readonly("generators", &geom::AttainableSet::generators,
                    "Distinct column directions after merging.")
      .def_readonly("failed", &geom::AttainableSet::failed, "Failed thruster indices.")
      .def_readonly("volume", &geom::AttainableSet::volume)
      .def_readonly("measure", &geom::AttainableSet::measure,
                    "Volume, area or length in its own dimension.")
      .def_readonly("origin_interior", &geom::AttainableSet::origin_interior)
      .def_readonly(
          "inscribed_radius", &geom::AttainableSet::inscribed_radius,
          "The largest ball about the origin inside the set (0 unless the origin is interior).")
      .def_readonly("sphere_radius", &geom::AttainableSet::sphere_radius)
      .def_readonly("sphere_covered", &geom::AttainableSet::sphere_covered,
                    "Exact: sphere_radius <= inscribed_radius (None without a sphere).")
      .def_property_readonly(
          "vertices",
          [](const geom::AttainableSet& s) { return Eigen::MatrixXd(s.vertices.transpose()); },
          "(V, 3) in 3-D (empty in 6-D, where vertices are not listed).")
      .def_property_readonly("vertex_count",
                             [](const geom::AttainableSet& s) { return geom::vertex_count(s); })
      .def_property_readonly("facet_normals", &facet_normals, "(F, D) unit outward normals.")
      .def_property_readonly("facet_offsets", &facet_offsets,
                             "(F,) offsets: normal . x <= offset on the set.")
      .def_property_readonly("facet_count",
                             [](const geom::AttainableSet& s) { return s.facets.size(); })
      .def(
          "facet",
          [](const geom::AttainableSet& s, std::size_t k) {
            if (k >= s.facets.size())
              throw py::index_error("AttainableSet.facet(k): k out of range");
            const geom::AttainableFacet f = s.facets[k];
            py::dict out;
            out["normal"] = Eigen::VectorXd(f.normal);
            out["offset"] = f.offset;
            out["at_max"] = std::vector<int>(f.at_max.begin(), f.at_max.end());
            out["at_min"] = std::vector<int>(f.at_min.begin(), f.at_min.end());
            out["free"] = std::vector<int>(f.free.begin(), f.free.end());
            out["vertices"] = std::vector<int>(f.vertices.begin(), f.vertices.end());
            return out;
          },
          py::arg("k"),
          "Facet k: normal, offset, thruster indices at max / min / free, vertex polygon (3-D).")
      .def("__repr__", [](const geom::AttainableSet& s) {
        return std::string("<thrustspace.AttainableSet ") + geom::space_name(s.space) +
               " volume=" + geom::format_number(s.volume) +
               " inscribed_radius=" + geom::format_number(s.inscribed_radius) + ">";
      });

  m.def(
      "attainable_set",
      [](const LayoutPtr& layout, const std::string& space, const py::object& failed,
         std::optional<double> sphere, double force_scale, const py::object& stuck_on,
         bool vertices) {
        geom::AttainableSetOptions o;
        o.space = space_argument(space, "attainable_set(space)");
        o.failed = thruster_argument(*layout, failed, "attainable_set(failed)");
        o.stuck_on = thruster_argument(*layout, stuck_on, "attainable_set(stuck_on)");
        o.sphere_radius = sphere;
        o.force_scale_m = force_scale;
        o.vertices = vertices;
        if (sphere && !(*sphere > 0.0)) {
          throw geom::InputError("attainable_set(sphere)", "", "a radius > 0",
                                 geom::format_number(*sphere));
        }
        py::gil_scoped_release release;
        return std::make_shared<geom::AttainableSet>(geom::attainable_set(*layout, o));
      },
      py::arg("layout"), py::arg("space") = "torque", py::arg("failed") = py::none(),
      py::arg("sphere") = py::none(), py::arg("force_scale") = 1.0,
      py::arg("stuck_on") = py::none(), py::arg("vertices") = true, R"doc(
The exact attainable set of `layout` in `space` ("torque", "force", "wrench") with `failed` thrusters
off (ids, 0-based indices, or "1,8") and `stuck_on` ones at max thrust; `sphere` [N·m or N] is the
required sphere whose coverage is decided exactly; `force_scale` [m] scales force rows in wrench space.)doc");

  py::class_<RedundancyResult>(m, "Redundancy", "Crawford's hyperplane-cut test, exact.")
      .def_property_readonly("space",
                             [](const RedundancyResult& r) { return geom::space_name(r.r.space); })
      .def_property_readonly("dimension", [](const RedundancyResult& r) { return r.r.dimension; })
      .def_property_readonly("rank", [](const RedundancyResult& r) { return r.r.rank; })
      .def_property_readonly(
          "level", [](const RedundancyResult& r) { return r.r.level; },
          "Failures always tolerated (-1: not positively spanning).")
      .def_property_readonly("positively_spanning",
                             [](const RedundancyResult& r) { return r.r.positively_spanning; })
      .def_property_readonly("hyperplanes",
                             [](const RedundancyResult& r) { return r.r.hyperplanes; })
      .def_property_readonly("minimal_cut_set_indices",
                             [](const RedundancyResult& r) { return r.r.minimal_cut_sets; })
      .def_property_readonly(
          "minimal_cut_sets",
          [](const RedundancyResult& r) {
            py::list cuts;
            for (const auto& cut : r.r.minimal_cut_sets) cuts.append(ids_of(*r.layout, cut));
            return cuts;
          },
          "Minimal cut sets as ids.")
      .def_property_readonly(
          "critical_normals",
          [](const RedundancyResult& wrapped) {
            const geom::Redundancy& r = wrapped.r;
            Eigen::MatrixXd out(static_cast<Eigen::Index>(r.critical.size()), r.dimension);
            for (std::size_t k = 0; k < r.critical.size(); ++k)
              out.row(static_cast<Eigen::Index>(k)) = r.critical[k].normal.transpose();
            return out;
          },
          "(C, D) normals of the critical hyperplanes; their weak side is normal . x > 0.");

  m.def(
      "redundancy",
      [](const LayoutPtr& layout, const std::string& space, const py::object& failed) {
        const geom::Space s = space_argument(space, "redundancy(space)");
        const std::vector<int> f = thruster_argument(*layout, failed, "redundancy(failed)");
        RedundancyResult out;
        out.layout = layout;
        {
          py::gil_scoped_release release;
          out.r = geom::redundancy(*layout, s, f);
        }
        return out;
      },
      py::arg("layout"), py::arg("space") = "torque", py::arg("failed") = py::none(), R"doc(
The redundancy level (failures always tolerated) and the minimal cut sets (as ids; indices in
minimal_cut_set_indices), exact.)doc");

  py::class_<AuditResult>(m, "AuditResult", R"doc(
An audit: `records`, a numpy structured array (AUDIT_RECORD_DTYPE: failed as a bit mask over thruster
indices, failures, active, redundancy_level, ams_volume, inscribed_radius, covered 1/0/-1), and the
summary.)doc")
      .def_readonly("records", &AuditResult::records)
      .def_property_readonly("thrusters", [](const AuditResult& a) { return a.summary.thrusters; })
      .def_property_readonly("subsets_checked",
                             [](const AuditResult& a) { return a.summary.subsets_checked; })
      .def_property_readonly("redundancy_level",
                             [](const AuditResult& a) { return a.summary.redundancy_level; })
      .def_property_readonly(
          "active_states_by_failures",
          [](const AuditResult& a) { return a.summary.active_states_by_failures; })
      .def_property_readonly("subsets_by_failures",
                             [](const AuditResult& a) { return a.summary.subsets_by_failures; })
      .def_property_readonly("minimal_cut_set_indices",
                             [](const AuditResult& a) { return a.summary.minimal_cut_sets; })
      .def_property_readonly(
          "worst_inscribed_radius_by_failures",
          [](const AuditResult& a) {
            py::list out;
            for (const auto& w : a.summary.worst_inscribed_radius_by_failures) {
              py::dict row;
              row["failures"] = w.failures;
              row["inscribed_radius"] = w.inscribed_radius;
              row["failed"] = ids_of(*a.layout, geom::mask_indices(w.failed, a.layout->size()));
              row["mask"] = w.failed;
              out.append(row);
            }
            return out;
          },
          "Per number of failures: the smallest inscribed radius and the first subset attaining it "
          "(ids and mask).")
      .def_property_readonly(
          "minimal_cut_sets",
          [](const AuditResult& a) {
            py::list cuts;
            for (const auto& cut : a.summary.minimal_cut_sets) cuts.append(ids_of(*a.layout, cut));
            return cuts;
          },
          "Minimal cut sets as ids.")
      .def_property_readonly(
          "smallest_volume_by_failures",
          [](const AuditResult& a) { return a.summary.smallest_volume_by_failures; })
      .def_property_readonly(
          "covered_states_by_failures",
          [](const AuditResult& a) { return a.summary.covered_states_by_failures; })
      .def_property_readonly(
          "required_thrust", [](const AuditResult& a) { return a.summary.required_thrust_N; },
          "[N] the smallest common max thrust covering the sphere after any `tolerate` failures.")
      .def_property_readonly("tolerate", [](const AuditResult& a) { return a.summary.tolerate; })
      .def_property_readonly("exact_fallbacks",
                             [](const AuditResult& a) { return a.summary.exact_fallbacks; })
      .def_property_readonly("cancelled", [](const AuditResult& a) { return a.summary.cancelled; });

  m.def(
      "audit",
      [](const LayoutPtr& layout, const std::string& space, std::optional<int> max_failures,
         std::optional<double> sphere, std::optional<int> tolerate, int threads, double force_scale,
         bool records) {
        const geom::AuditOptions base = audit_options(*layout, space, max_failures, sphere,
                                                      tolerate, threads, force_scale, "audit");
        if (records) {
          const geom::AuditWork work = geom::audit_work_estimate(layout->size(), max_failures);
          if (work.subsets > kMaxRecordArray) {
            throw geom::InputError(
                "audit(records)", "",
                "records=False or audit_records() beyond 134217728 subsets (one array)",
                geom::format_number(work.subsets, 6) + " subsets");
          }
        }
        AuditResult result;
        result.layout = layout;
        std::vector<AuditRow> rows;
        {
          geom::AuditOptions o = base;
          if (records) {
            o.on_records = [&rows](const std::vector<geom::SubsetRecord>& batch) {
              for (const auto& r : batch) rows.push_back(audit_row(r));
            };
          }
          py::gil_scoped_release release;
          result.summary = geom::audit(*layout, o);
        }
        if (records) result.records = rows_array(rows);
        return result;
      },
      py::arg("layout"), py::arg("space") = "torque", py::arg("max_failures") = py::none(),
      py::arg("sphere") = py::none(), py::arg("tolerate") = py::none(), py::arg("threads") = 0,
      py::arg("force_scale") = 1.0, py::arg("records") = true, R"doc(
Every failure subset (of at most `max_failures` thrusters when given), exactly: activity, redundancy
level, AMS volume, inscribed radius, coverage of `sphere`; the required thrust for `tolerate`
failures. Records in the audit's order (by size then lexicographic with max_failures, else Gray
code). For very large audits use audit_records() (streams) or records=False.)doc");

  py::class_<AuditStream>(m, "AuditStream", R"doc(
An iterator over an audit's records in batches (numpy structured arrays of AUDIT_RECORD_DTYPE), the
audit running on its own thread with at most a few batches queued; `summary` once exhausted;
close() (or leaving a `with` block) cancels it.)doc")
      .def("__iter__", [](AuditStream& s) -> AuditStream& { return s; })
      .def("__next__", &AuditStream::Next)
      .def("close", &AuditStream::Close)
      .def("__enter__", [](AuditStream& s) -> AuditStream& { return s; })
      .def("__exit__", [](AuditStream& s, const py::args&) { s.Close(); })
      .def_property_readonly("summary", &AuditStream::Summary);

  m.def(
      "audit_records",
      [](const LayoutPtr& layout, const std::string& space, std::optional<int> max_failures,
         std::optional<double> sphere, std::optional<int> tolerate, int threads, double force_scale,
         std::size_t batch) {
        if (batch == 0)
          throw geom::InputError("audit_records(batch)", "", "a batch size >= 1", "0");
        geom::AuditOptions o = audit_options(*layout, space, max_failures, sphere, tolerate,
                                             threads, force_scale, "audit_records");
        return std::make_unique<AuditStream>(layout, std::move(o), batch);
      },
      py::arg("layout"), py::arg("space") = "torque", py::arg("max_failures") = py::none(),
      py::arg("sphere") = py::none(), py::arg("tolerate") = py::none(), py::arg("threads") = 0,
      py::arg("force_scale") = 1.0, py::arg("batch") = 65536,
      "The audit of audit() as a stream of record batches (bounded memory).");

  m.def(
      "mask_ids",
      [](const LayoutPtr& layout, uint64_t mask) {
        return ids_of(*layout, geom::mask_indices(mask, layout->size()));
      },
      py::arg("layout"), py::arg("mask"),
      "The ids of the thrusters in an audit record's failure mask.");

  m.def(
      "reliability",
      [](const LayoutPtr& layout, const std::string& space, std::optional<double> duration,
         const std::string& method, int curve_points) {
        reliability::ReliabilityOptions o;
        o.space = space_argument(space, "reliability(space)");
        o.duration_s = duration;
        if (method == "auto") {
          o.method = reliability::Method::kAuto;
        } else if (method == "enumeration") {
          o.method = reliability::Method::kEnumeration;
        } else if (method == "cut-sets") {
          o.method = reliability::Method::kCutSets;
        } else {
          throw geom::InputError("reliability(method)", "",
                                 "\"auto\", \"enumeration\" or \"cut-sets\"", "\"" + method + "\"");
        }
        if (curve_points < 0)
          throw geom::InputError("reliability(curve_points)", "", "an integer >= 0",
                                 std::to_string(curve_points));
        o.curve_points = curve_points;
        reliability::LayoutReliability r;
        {
          py::gil_scoped_release release;
          r = reliability::layout_reliability(*layout, o);
        }
        return reliability_dict(*layout, r);
      },
      py::arg("layout"), py::arg("space") = "torque", py::arg("duration") = py::none(),
      py::arg("method") = "auto", py::arg("curve_points") = 101, R"doc(
The probability that the layout is still active (positively spanning) after `duration` [s] (the
mission's when None), exact (enumeration or a BDD of the minimal cut sets), with Birnbaum
importances, MTTF and R(t) as a (points, 2) array.)doc");
}

}  // namespace thrustspace::python
