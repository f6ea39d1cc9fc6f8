// Binding of the multigrid-preconditioned CG of the flow systems.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/vector.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "arrays.h"
#include "checks.h"
#include "flow/amg_solver.h"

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

void init(Solver* self, nb::handle indptr, nb::handle indices, nb::handle data,
          nb::handle dirichlet, double strength, int threads) {
  const Doubles fixed(kName, "dirichlet", dirichlet, {-1}, "(n,)");
  require_finite(fixed);
  if (!(strength > 0.0 && strength <= 1.0))
    fail(kName, "strength = " + num(strength) + ": a fraction of the strongest coupling, in "
                                                "(0, 1]");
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

}  // namespace

void export_amg_solver(nb::module_& m) {
  nb::class_<Solver>(m, kName,
                     "CG preconditioned by aggregation multigrid for the pressure system A of "
                     "flow through conductances (scipy CSR arrays indptr, indices, data; "
                     "dirichlet (n,) the conductance of each unknown to fixed pressures). "
                     "The hierarchy is built once; solve(b, rtol, max_iterations) -> (x, "
                     "iterations, residual of the CG recurrence relative to ||b||).")
      .def("__init__", &init, nb::arg("indptr"), nb::arg("indices"), nb::arg("data"),
           nb::arg("dirichlet"), nb::arg("strength") = 0.1, nb::arg("threads") = 0)
      .def("solve", &solve, nb::arg("b"), nb::arg("rtol"), nb::arg("max_iterations") = 1000)
      .def_prop_ro("level_sizes", [](const Solver& s) { return s.core->level_sizes(); })
      .def_prop_ro("level_nonzeros", [](const Solver& s) { return s.core->level_nonzeros(); });
}
