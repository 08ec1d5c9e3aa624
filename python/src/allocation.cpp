// Control allocators (one demand or a vectorised batch) and the allocator comparison.

#include <algorithm>

#include "alloc/allocator.h"
#include "alloc/compare.h"
#include "geom/audit.h"
#include "geom/input_error.h"
#include "geom/parallel.h"
#include "python/src/bindings.h"

namespace thrustspace::python {

namespace {

// An allocator with the problem it was built for (allocators keep a reference to it).
class PyAllocator {
 public:
  PyAllocator(LayoutPtr layout, const std::string& name, geom::Space space,
              const std::vector<int>& failed, const alloc::AllocatorOptions& options)
      : layout_(std::move(layout)),
        problem_(std::make_unique<alloc::AllocationProblem>(
            alloc::allocation_problem(*layout_, space, failed))),
        allocator_(alloc::make_allocator(name, *problem_, options)),
        uses_lp_(name == "lp") {}
  ~PyAllocator() {
    allocator_.reset();
    problem_.reset();
  }
  PyAllocator(const PyAllocator&) = delete;
  PyAllocator& operator=(const PyAllocator&) = delete;

  std::string Name() const { return allocator_->name(); }
  int Dimension() const { return problem_->dimension(); }
  int Thrusters() const { return problem_->thrusters(); }
  geom::Space Space() const { return problem_->space; }
  const std::vector<bool>& Failed() const { return problem_->failed; }

  py::object Allocate(const py::handle& demands, int threads) const {
    const int d = Dimension(), n = Thrusters();
    const py::array_t<double> array =
        py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(demands);
    if (!array || (array.ndim() != 1 && array.ndim() != 2) || array.shape(array.ndim() - 1) != d) {
      throw geom::InputError("Allocator.allocate(demands)", "",
                             "a demand of shape (" + std::to_string(d) +
                                 ",) or demands of shape (N, " + std::to_string(d) + ")",
                             describe(demands));
    }
    const double* in = array.data();
    for (py::ssize_t k = 0; k < array.size(); ++k) {
      if (!std::isfinite(in[k])) {
        throw geom::InputError("Allocator.allocate(demands)", "", "finite numbers",
                               geom::format_number(in[k]));
      }
    }
    if (array.ndim() == 1) {
      alloc::Allocation a;
      {
        py::gil_scoped_release release;
        a = allocator_->allocate(Eigen::Map<const Eigen::VectorXd>(in, d));
      }
      return py::cast(std::move(a));
    }
    const py::ssize_t rows = array.shape(0);
    py::array_t<double> thrust({rows, static_cast<py::ssize_t>(n)});
    py::array_t<double> achieved({rows, static_cast<py::ssize_t>(d)});
    py::array_t<double> residual({rows, static_cast<py::ssize_t>(d)});
    py::array_t<int8_t> status(rows);
    double* t = thrust.mutable_data();
    double* a = achieved.mutable_data();
    double* r = residual.mutable_data();
    int8_t* s = status.mutable_data();
    {
      py::gil_scoped_release release;
      const auto one = [&](py::ssize_t k) {
        const alloc::Allocation out =
            allocator_->allocate(Eigen::Map<const Eigen::VectorXd>(in + k * d, d));
        std::copy(out.thrust_N.data(), out.thrust_N.data() + n, t + k * n);
        std::copy(out.achieved.data(), out.achieved.data() + d, a + k * d);
        std::copy(out.residual.data(), out.residual.data() + d, r + k * d);
        s[k] = static_cast<int8_t>(out.status);
      };
      // lp holds GLPK objects of the thread that built them (GLPK's memory is per thread): it runs
      // on this thread. The others are thread-safe and stateless: chunks over the cores.
      constexpr py::ssize_t kChunk = 512;
      const py::ssize_t chunks = (rows + kChunk - 1) / kChunk;
      if (uses_lp_ || threads == 1 || chunks <= 1) {
        for (py::ssize_t k = 0; k < rows; ++k) one(k);
      } else {
        geom::parallel_for(static_cast<std::size_t>(chunks), threads, [&](std::size_t c) {
          const py::ssize_t end =
              std::min<py::ssize_t>(rows, (static_cast<py::ssize_t>(c) + 1) * kChunk);
          for (py::ssize_t k = static_cast<py::ssize_t>(c) * kChunk; k < end; ++k) one(k);
        });
      }
    }
    py::dict out;
    out["thrust"] = thrust;
    out["achieved"] = achieved;
    out["residual"] = residual;
    out["status_code"] = status;
    return out;
  }

 private:
  LayoutPtr layout_;
  std::unique_ptr<alloc::AllocationProblem> problem_;
  std::unique_ptr<alloc::Allocator> allocator_;
  bool uses_lp_ = false;
};

Eigen::VectorXd optional_vector(const py::handle& value, int n, const std::string& where) {
  if (value.is_none()) return {};
  const Eigen::VectorXd v = vector_argument(value, n, where);
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(v(k)))
      throw geom::InputError(where, "", "finite numbers", geom::format_number(v(k)));
  }
  return v;
}

py::dict reach_dict(const alloc::AllocatorComparisonRow& row) {
  py::dict entry;
  entry["name"] = row.name;
  if (!row.reach) {
    entry["skipped"] = row.skipped;
    return entry;
  }
  const alloc::AllocatorReach& r = *row.reach;
  entry["method"] = r.method;
  const bool exact = r.exact();
  entry["exact"] = exact;
  entry["attainable_volume"] = exact ? py::cast(r.volume) : py::none();
  entry["volume_ratio"] = exact ? py::cast(r.volume_ratio) : py::none();
  entry["inscribed_radius"] = exact ? py::cast(r.inscribed_radius) : py::none();
  entry["volume_lower"] = r.volume;
  entry["volume_upper"] = r.volume_upper;
  entry["volume_ratio_lower"] = r.volume_ratio;
  entry["volume_ratio_upper"] = r.volume_ratio_upper;
  entry["inscribed_radius_lower"] = r.inscribed_radius;
  entry["inscribed_radius_upper"] = r.inscribed_radius_upper;
  entry["samples"] = r.samples;
  if (r.pieces > 0) entry["pieces"] = r.pieces;
  if (r.covering_radius >= 0.0) {
    entry["covering_radius_lower"] = r.covering_radius;
    entry["covering_radius_upper"] = r.covering_radius_upper;
    entry["covering_radius"] = r.covering_exact ? py::cast(r.covering_radius) : py::none();
  }
  if (!row.skipped.empty()) entry["note"] = row.skipped;
  return entry;
}

}  // namespace

void bind_allocation(py::module_& m) {
  m.attr("ALLOCATORS") = alloc::allocator_names();
  m.attr("STATUS_NAMES") = py::make_tuple("exact", "saturated", "infeasible");

  py::class_<alloc::Allocation>(m, "Allocation",
                                "One allocation: thrust within bounds, 0 on failed thrusters.")
      .def_readonly("thrust", &alloc::Allocation::thrust_N, "[N] (n,)")
      .def_readonly("achieved", &alloc::Allocation::achieved, "(D,) columns x thrust")
      .def_readonly("residual", &alloc::Allocation::residual, "(D,) demand - achieved")
      .def_property_readonly(
          "status", [](const alloc::Allocation& a) { return alloc::status_name(a.status); },
          "\"exact\", \"saturated\" or \"infeasible\"")
      .def_readonly("why", &alloc::Allocation::why)
      .def("__repr__", [](const alloc::Allocation& a) {
        return std::string("<thrustspace.Allocation ") + alloc::status_name(a.status) + ">";
      });

  py::class_<PyAllocator>(m, "Allocator", R"doc(
A control allocator on a layout's columns in one space (failed thrusters always 0 N). allocate() takes
one demand (D,) and returns an Allocation, or N demands (N, D) and returns a dict of arrays: thrust
(N, n), achieved (N, D), residual (N, D), status_code (N,) int8 indexing STATUS_NAMES; the batch runs
without the GIL, on every core (lp: on the calling thread).)doc")
      .def_property_readonly("name", &PyAllocator::Name)
      .def_property_readonly("dimension", &PyAllocator::Dimension)
      .def_property_readonly("thrusters", &PyAllocator::Thrusters)
      .def_property_readonly("space",
                             [](const PyAllocator& a) { return geom::space_name(a.Space()); })
      .def("allocate", &PyAllocator::Allocate, py::arg("demands"), py::arg("threads") = 0,
           "Allocates one demand (D,) or a batch (N, D); threads 0: one per core.");

  m.def(
      "make_allocator",
      [](const std::string& name, const LayoutPtr& layout, const std::string& space,
         const py::object& failed, const py::object& lp_cost, double qp_thrust_weight,
         const py::object& qp_thrust_weights, const py::object& qp_preferred_thrust,
         const py::object& qp_axis_weights, int enum_levels, double enum_max_combinations,
         const py::object& enum_axis_weights) {
        const geom::Space s = space_argument(space, "make_allocator(space)");
        const std::vector<int> f = thruster_argument(*layout, failed, "make_allocator(failed)");
        const int n = layout->size(), d = geom::dimension(s);
        alloc::AllocatorOptions o;
        o.lp_cost = optional_vector(lp_cost, n, "make_allocator(lp_cost)");
        o.qp_thrust_weight = qp_thrust_weight;
        o.qp_thrust_weights =
            optional_vector(qp_thrust_weights, n, "make_allocator(qp_thrust_weights)");
        o.qp_preferred_thrust =
            optional_vector(qp_preferred_thrust, n, "make_allocator(qp_preferred_thrust)");
        o.qp_axis_weights = optional_vector(qp_axis_weights, d, "make_allocator(qp_axis_weights)");
        o.enum_levels = enum_levels;
        o.enum_max_combinations = enum_max_combinations;
        o.enum_axis_weights =
            optional_vector(enum_axis_weights, d, "make_allocator(enum_axis_weights)");
        py::gil_scoped_release release;
        return std::make_unique<PyAllocator>(layout, name, s, f, o);
      },
      py::arg("name"), py::arg("layout"), py::arg("space") = "torque",
      py::arg("failed") = py::none(), py::arg("lp_cost") = py::none(),
      py::arg("qp_thrust_weight") = alloc::AllocatorOptions{}.qp_thrust_weight,
      py::arg("qp_thrust_weights") = py::none(), py::arg("qp_preferred_thrust") = py::none(),
      py::arg("qp_axis_weights") = py::none(),
      py::arg("enum_levels") = alloc::AllocatorOptions{}.enum_levels,
      py::arg("enum_max_combinations") = alloc::AllocatorOptions{}.enum_max_combinations,
      py::arg("enum_axis_weights") = py::none(), R"doc(
An allocator by name (ALLOCATORS: pinv, rpi, direct, lp, qp, enum) on `layout` in `space` with
`failed` thrusters; the options are AllocatorOptions' (alloc/allocator.h).)doc");

  m.def(
      "compare",
      [](const LayoutPtr& layout, const std::string& space, const py::object& failed, int samples,
         std::optional<double> sphere, const py::object& stuck_on, int max_failures,
         std::optional<int> tolerate, int sweep_samples) {
        const geom::Space s = space_argument(space, "compare(space)");
        const std::vector<int> f = thruster_argument(*layout, failed, "compare(failed)");
        const std::vector<int> stuck = thruster_argument(*layout, stuck_on, "compare(stuck_on)");
        if (samples < 1)
          throw geom::InputError("compare(samples)", "", "an integer >= 1",
                                 std::to_string(samples));
        if (sweep_samples < 1) {
          throw geom::InputError("compare(sweep_samples)", "", "an integer >= 1",
                                 std::to_string(sweep_samples));
        }
        if (max_failures < 0)
          throw geom::InputError("compare(max_failures)", "", "an integer >= 0",
                                 std::to_string(max_failures));
        if (sphere && !(*sphere > 0.0))
          throw geom::InputError("compare(sphere)", "", "a radius > 0",
                                 geom::format_number(*sphere));
        // As `thrustspace compare`: with a sphere, the sweep reaches `tolerate` failures (the
        // mission's redundancy level by default) for the required thrust per allocator.
        const int k_tolerate = tolerate.value_or(layout->mission.redundancy_level.value_or(0));
        if (k_tolerate < 0)
          throw geom::InputError("compare(tolerate)", "", "an integer >= 0",
                                 std::to_string(k_tolerate));
        const int sweep = std::max(max_failures, sphere ? k_tolerate : 0);
        alloc::AllocatorComparison c;
        alloc::FailureSweep swept;
        {
          py::gil_scoped_release release;
          c = alloc::compare_allocators(*layout, s, f, samples, sphere, stuck);
          if (sweep > 0)
            swept = alloc::compare_under_failures(*layout, s, f, sweep, k_tolerate, sweep_samples,
                                                  nullptr, stuck);
        }
        py::dict out;
        out["name"] = layout->name;
        out["space"] = geom::space_name(s);
        out["failed"] = ids_of(*layout, f);
        out["stuck_on"] = ids_of(*layout, stuck);
        out["ams_volume"] = c.ams.volume;
        out["ams_inscribed_radius"] = c.ams.inscribed_radius;
        py::list rows;
        for (const auto& row : c.rows) rows.append(reach_dict(row));
        out["allocators"] = rows;
        py::list worst;
        for (const auto& [k, per] : swept.worst) {
          if (k > max_failures) continue;
          py::list list;
          for (const auto& [name, w] : per) {
            py::dict item;
            item["name"] = name;
            item["failed"] = ids_of(*layout, geom::mask_indices(w.mask, layout->size()));
            const bool exact = w.exact && w.ratio.exact();
            item["exact"] = exact;
            item["worst_volume_ratio"] = exact ? py::cast(w.ratio.lower) : py::none();
            item["worst_volume_ratio_lower"] = w.ratio.lower;
            item["worst_volume_ratio_upper"] = w.ratio.upper;
            list.append(item);
          }
          py::dict entry;
          entry["failures"] = k;
          entry["allocators"] = list;
          worst.append(entry);
        }
        out["worst_by_failures"] = worst;
        py::dict required;
        if (sphere) {
          const auto finite = [](double v) { return std::isfinite(v) ? py::cast(v) : py::none(); };
          for (const auto& [name, radius] : swept.smallest_radius) {
            const alloc::Bracket thrust = alloc::required_thrust(*sphere, radius);
            if (radius.exact()) {
              required[py::str(name)] = finite(thrust.upper);
            } else {
              py::dict bracket;
              bracket["lower"] = finite(thrust.lower);
              bracket["upper"] = finite(thrust.upper);
              required[py::str(name)] = bracket;
            }
          }
        }
        out["required_thrust_N"] = required;
        out["tolerate"] = k_tolerate;
        out["sphere_radius"] = sphere;
        return out;
      },
      py::arg("layout"), py::arg("space") = "torque", py::arg("failed") = py::none(),
      py::arg("samples") = 2000, py::arg("sphere") = py::none(), py::arg("stuck_on") = py::none(),
      py::arg("max_failures") = 0, py::arg("tolerate") = py::none(), py::arg("sweep_samples") = 40,
      R"doc(
Every allocator's reach against the exact attainable set (keys as `thrustspace compare --json`): exact
values where exact (lp, direct, qp: the AMS itself; pinv's polytope), proven brackets otherwise
(volume_lower/upper, inscribed_radius_lower/upper); enum's covering radius of `sphere`. With
`max_failures` the worst subset per number of failures ("worst_by_failures"); with `sphere`, the
required thrust per allocator after any `tolerate` failures (the mission's redundancy level by
default), exact or bracketed.)doc");
}

}  // namespace thrustspace::python
