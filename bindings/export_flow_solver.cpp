// Bindings of the flow systems: their assembly and the multigrid-preconditioned CG.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "arrays.h"
#include "checks.h"
#include "flow/amg_solver.h"
#include "flow/pressure_system.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

constexpr const char* kName = "AmgSolver";

/// The CSR arrays of a square matrix of n rows, checked, with 32-bit columns.
tetrapore::CsrMatrix csr_matrix(nb::handle indptr, nb::handle indices, nb::handle data,
                                std::int64_t n) {
  if (n >= std::numeric_limits<std::int32_t>::max())
    fail(kName, "the system has " + std::to_string(n) + " unknowns: at most 2^31 - 2");
  const Ints ptr(kName, "indptr", indptr, {n + 1}, "(n + 1,) with n the length of dirichlet");
  const Ints col(kName, "indices", indices, {-1}, "(nnz,)");
  const Doubles val(kName, "data", data, {col.rows()}, "(nnz,) with nnz the length of indices");
  require_finite(val);
  if (ptr[0] != 0 || ptr[n] != col.rows())
    fail(kName, "indptr must run from 0 to the length of indices (" +
                    std::to_string(col.rows()) + "), got " + std::to_string(ptr[0]) + " to " +
                    std::to_string(ptr[n]) + ": pass a.indptr of a scipy CSR matrix");
  for (std::int64_t i = 0; i < n; ++i)
    if (ptr[i + 1] < ptr[i])
      fail(kName, "indptr decreases at " + std::to_string(i + 1) + ": it must be non-decreasing");
  require_ids(col, 0, n - 1, "a column, 0 to n - 1 = " + std::to_string(n - 1));
  tetrapore::CsrMatrix a;
  a.n = n;
  a.ptr.assign(ptr.data(), ptr.data() + n + 1);
  a.col.assign(col.data(), col.data() + col.rows());
  a.val.assign(val.data(), val.data() + val.rows());
  return a;
}

struct Solver {
  std::unique_ptr<tetrapore::AmgSolver> core;
  std::int64_t n = 0;
};

void check_strength(const char* fn, double strength) {
  if (!(strength > 0.0 && strength <= 1.0))
    fail(fn, "strength = " + num(strength) + ": a fraction of the strongest coupling, in "
                                             "(0, 1]");
}

void init(Solver* self, nb::handle indptr, nb::handle indices, nb::handle data,
          nb::handle dirichlet, double strength, int threads) {
  const Doubles fixed(kName, "dirichlet", dirichlet, {-1}, "(n,)");
  require_finite(fixed);
  check_strength(kName, strength);
  require_threads(kName, threads);
  tetrapore::CsrMatrix a = csr_matrix(indptr, indices, data, fixed.rows());
  auto* s = new (self) Solver();
  s->n = fixed.rows();
  try {
    nb::gil_scoped_release release;
    s->core = std::make_unique<tetrapore::AmgSolver>(std::move(a), fixed.data(), strength,
                                                     threads);
  } catch (const std::invalid_argument& e) {
    s->~Solver();
    fail(kName, e.what());
  }
}

nb::tuple solve(Solver& self, nb::handle b, double rtol, int max_iterations) {
  const Doubles rhs("AmgSolver.solve", "b", b, {self.n}, "(n,) with n the unknowns");
  require_finite(rhs);
  if (!(rtol > 0.0 && rtol < 1.0))
    fail("AmgSolver.solve", "rtol = " + num(rtol) + ": a relative residual in (0, 1)");
  if (max_iterations < 1)
    fail("AmgSolver.solve", "max_iterations = " + std::to_string(max_iterations) +
                                ": at least 1");
  std::vector<double> x(static_cast<std::size_t>(self.n));
  tetrapore::AmgSolveInfo info;
  {
    nb::gil_scoped_release release;
    info = self.core->solve(rhs.data(), x.data(), rtol, max_iterations);
  }
  return nb::make_tuple(to_numpy(std::move(x), {static_cast<std::size_t>(self.n)}),
                        info.iterations, info.residual);
}

/// b - A x, each row summed in column order (as SciPy's product).
nb::ndarray<nb::numpy, double> residual(Solver& self, nb::handle b, nb::handle x) {
  const Doubles rhs("AmgSolver.residual", "b", b, {self.n}, "(n,) with n the unknowns");
  const Doubles at("AmgSolver.residual", "x", x, {self.n}, "(n,) with n the unknowns");
  std::vector<double> r(static_cast<std::size_t>(self.n));
  {
    nb::gil_scoped_release release;
    self.core->residual_in_double(rhs.data(), at.data(), r.data());
  }
  return to_numpy(std::move(r), {static_cast<std::size_t>(self.n)});
}

/// The checked system of `pressure_system` and `pressure_solver`.
tetrapore::PressureSystem assemble(const char* fn, nb::handle edges, nb::handle g,
                                   nb::handle fixed, int threads) {
  const Doubles p(fn, "fixed", fixed, {-1}, "(n,)");
  const std::int64_t n = p.rows();
  for (std::int64_t i = 0; i < n; ++i)
    if (std::isinf(p[i]))
      fail(fn, p.at(i) + " is " + num(p[i]) + ": a fixed pressure (Pa) must be finite (NaN "
                                              "for a free node)");
  const Ints e(fn, "edges", edges, {-1, 2}, "(T, 2)");
  require_ids(e, 0, n - 1, "a node id, 0 to n - 1 = " + std::to_string(n - 1));
  for (std::int64_t k = 0; k < e.rows(); ++k)
    if (e[2 * k] == e[2 * k + 1])
      fail(fn, "edges row " + std::to_string(k) + " joins node " + std::to_string(e[2 * k]) +
                   " to itself: an edge joins two different nodes");
  const Doubles c(fn, "g", g, {e.rows()}, "(T,) with T the rows of edges");
  for (std::int64_t k = 0; k < c.rows(); ++k)
    if (!(c[k] >= 0.0) || !std::isfinite(c[k]))
      fail(fn, c.at(k) + " is " + num(c[k]) + ": a conductance (m^3 / (Pa s)) must be finite "
                                              "and >= 0");
  require_threads(fn, threads);
  try {
    nb::gil_scoped_release release;
    return tetrapore::pressure_system(
        n, reinterpret_cast<const std::array<std::int64_t, 2>*>(e.data()), c.data(), e.rows(),
        p.data(), threads);
  } catch (const std::invalid_argument& error) {
    fail(fn, error.what());
  }
}

nb::tuple pressure_system(nb::handle edges, nb::handle g, nb::handle fixed, int threads) {
  tetrapore::PressureSystem s = assemble("pressure_system", edges, g, fixed, threads);
  const std::size_t f = s.free.size(), nnz = s.a.col.size();
  return nb::make_tuple(to_numpy(std::move(s.a.ptr), {f + 1}), to_numpy(std::move(s.a.col), {nnz}),
                        to_numpy(std::move(s.a.val), {nnz}), to_numpy(std::move(s.rhs), {f}),
                        to_numpy(std::move(s.free), {f}), to_numpy(std::move(s.dirichlet), {f}));
}

/// The system of `pressure_system` with its matrix moved into an AmgSolver
/// (no copy of it in Python): (solver, b, free, dirichlet).
nb::tuple pressure_solver(nb::handle edges, nb::handle g, nb::handle fixed, double strength,
                          int threads) {
  const char* fn = "pressure_solver";
  check_strength(fn, strength);
  tetrapore::PressureSystem s = assemble(fn, edges, g, fixed, threads);
  Solver solver;
  solver.n = s.a.n;
  try {
    nb::gil_scoped_release release;
    solver.core = std::make_unique<tetrapore::AmgSolver>(std::move(s.a), s.dirichlet.data(),
                                                         strength, threads);
  } catch (const std::invalid_argument& e) {
    fail(fn, e.what());
  }
  const std::size_t f = s.free.size();
  return nb::make_tuple(nb::cast(std::move(solver), nb::rv_policy::move),
                        to_numpy(std::move(s.rhs), {f}), to_numpy(std::move(s.free), {f}),
                        to_numpy(std::move(s.dirichlet), {f}));
}

}  // namespace

void export_flow_solver(nb::module_& m) {
  m.def("pressure_system", &pressure_system, nb::arg("edges"), nb::arg("g"), nb::arg("fixed"),
        nb::arg("threads") = 0,
        "The SPD system of steady flow through conductances g (T,) m^3/(Pa s) on edges (T, 2), "
        "node pressures fixed (n,) Pa (NaN: free): (indptr, indices, data, b, free, dirichlet), "
        "on the free nodes joined to a fixed one by edges of g > 0.");
  m.def("pressure_solver", &pressure_solver, nb::arg("edges"), nb::arg("g"), nb::arg("fixed"),
        nb::arg("strength") = 0.1, nb::arg("threads") = 0,
        "The system of pressure_system with its matrix moved into an AmgSolver, without a "
        "copy in Python: (solver, b, free, dirichlet).");
  nb::class_<Solver>(m, kName,
                     "CG preconditioned by aggregation multigrid for the pressure system A of "
                     "flow through conductances (scipy CSR arrays indptr, indices, data; "
                     "dirichlet (n,) the conductance of each unknown to fixed pressures). "
                     "The rows fixed pressures hold are eliminated, the hierarchy is built "
                     "once; solve(b, rtol, max_iterations) -> (x, iterations, residual of the "
                     "CG recurrence relative to ||b||), to rtol min(||b||, ||b_c||) with b_c "
                     "the right-hand side left after the elimination.")
      .def("__init__", &init, nb::arg("indptr"), nb::arg("indices"), nb::arg("data"),
           nb::arg("dirichlet"), nb::arg("strength") = 0.1, nb::arg("threads") = 0)
      .def("solve", &solve, nb::arg("b"), nb::arg("rtol"), nb::arg("max_iterations") = 1000)
      .def("residual", &residual, nb::arg("b"), nb::arg("x"), "b - A x (n,), in double.")
      .def_prop_ro("level_sizes", [](const Solver& s) { return s.core->level_sizes(); })
      .def_prop_ro("level_nonzeros", [](const Solver& s) { return s.core->level_nonzeros(); });
}
