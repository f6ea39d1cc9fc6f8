// Bindings of the MS-P entry radius of throat cross-sections (SPEC 4.3).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>

#include <stdexcept>
#include <string>

#include "arrays.h"
#include "checks.h"
#include "common/parallel_for.h"
#include "network/entry_radius.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

/// The section of one (3, 6) row block [is_line, x, y, r, nx, ny] (m).
tetrapore::ThroatSection section_of(const double* rows) {
  tetrapore::ThroatSection sec;
  for (int i = 0; i < 3; ++i) {
    const double* row = rows + 6 * i;
    tetrapore::Solid2& s = sec.solid[i];
    s.is_line = row[0] != 0;
    s.x = row[1];
    s.y = row[2];
    s.r = row[3];
    s.nx = row[4];
    s.ny = row[5];
  }
  return sec;
}

/// Every is_line flag of (T, 3, 6) solids 0 or 1.
void require_line_flags(const char* fn, const Doubles& solids) {
  for (std::int64_t k = 0; k < solids.rows(); ++k)
    for (int i = 0; i < 3; ++i) {
      const double flag = solids[18 * k + 6 * i];
      if (flag != 0.0 && flag != 1.0)
        fail(fn, "solids[" + std::to_string(k) + ", " + std::to_string(i) + ", 0] = " +
                     num(flag) + ": is_line must be 0 (circle) or 1 (wall line)");
    }
}

nb::dict entry_radii(nb::handle solids_obj, nb::handle theta_obj, int threads, bool reorient) {
  const char* fn = "entry_radii";
  const Doubles solids(fn, "solids", solids_obj, {-1, 3, 6}, "(T, 3, 6)");
  const Doubles theta(fn, "theta", theta_obj, {-1}, "(T,)");
  const std::int64_t t = solids.rows();
  if (theta.rows() != t)
    fail(fn, "theta must have one value per section (" + std::to_string(t) + "), got " +
                 std::to_string(theta.rows()));
  require_threads(fn, threads);
  require_finite(solids);
  require_line_flags(fn, solids);
  for (std::int64_t k = 0; k < t; ++k)
    require_contact_angle(fn, ("theta[" + std::to_string(k) + "]").c_str(), theta[k]);
  std::vector<double> r_entry(t), r_ins(t), r_min(t), area(t), a_nw(t), l_nw(t), l_ns(t);
  std::vector<std::int64_t> status(t);
  const double* in = solids.data();
  const double* th = theta.data();
  {
    nb::gil_scoped_release release;
    tetrapore::parallel_for(t, threads, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t k = begin; k < end; ++k) {
        tetrapore::ThroatSection sec = section_of(in + 18 * k);
        try {
          if (reorient) sec = tetrapore::orient_counter_clockwise(sec);
          const tetrapore::EntryRadius e = tetrapore::entry_radius(sec, th[k]);
          r_entry[k] = e.r_entry;
          r_ins[k] = e.r_inscribed;
          r_min[k] = e.r_min;
          area[k] = e.void_area;
          a_nw[k] = e.area_nw;
          l_nw[k] = e.length_nw;
          l_ns[k] = e.length_ns;
          status[k] = e.status;
        } catch (const std::invalid_argument& err) {
          throw std::invalid_argument("section " + std::to_string(k) + ": " + err.what());
        }
      }
    });
  }
  const std::size_t n = static_cast<std::size_t>(t);
  nb::dict out;
  out["r_entry"] = to_numpy(std::move(r_entry), {n});
  out["r_inscribed"] = to_numpy(std::move(r_ins), {n});
  out["r_min"] = to_numpy(std::move(r_min), {n});
  out["void_area"] = to_numpy(std::move(area), {n});
  out["area_nw"] = to_numpy(std::move(a_nw), {n});
  out["length_nw"] = to_numpy(std::move(l_nw), {n});
  out["length_ns"] = to_numpy(std::move(l_ns), {n});
  out["status"] = to_numpy(std::move(status), {n});
  return out;
}

nb::tuple section_corner_films(nb::handle solids_obj, double theta, nb::handle r_obj) {
  const char* fn = "section_corner_films";
  const Doubles solids(fn, "solids", solids_obj, {-1, 3, 6}, "(T, 3, 6)");
  const std::int64_t t = solids.rows();
  const Doubles r(fn, "r", r_obj, {t}, "(T,) with T the sections");
  require_finite(solids);
  require_line_flags(fn, solids);
  require_positive(r, "m");
  require_contact_angle(fn, "theta", theta);
  std::vector<double> area(3 * t), wetted(3 * t);
  for (std::int64_t k = 0; k < t; ++k) {
    try {
      const tetrapore::CornerFilms c = tetrapore::corner_films(
          tetrapore::orient_counter_clockwise(section_of(solids.data() + 18 * k)), theta, r[k]);
      for (int q = 0; q < 3; ++q) {
        area[3 * k + q] = c.area[q];
        wetted[3 * k + q] = c.wetted[q];
      }
    } catch (const std::invalid_argument& err) {
      fail(fn, "section " + std::to_string(k) + ": " + err.what());
    }
  }
  const std::size_t n = static_cast<std::size_t>(t);
  return nb::make_tuple(to_numpy(std::move(area), {n, 3}), to_numpy(std::move(wetted), {n, 3}));
}

}  // namespace

void export_entry_radius(nb::module_& m) {
  m.def("entry_radii", &entry_radii, nb::arg("solids").none(), nb::arg("theta").none(),
        nb::arg("threads") = 1, nb::arg("reorient") = true,
        "MS-P entry radii of T throat sections. solids (T,3,6) rows [is_line, x, y, r, nx, ny] "
        "(m), theta (T,) radians -> dict of (T,) arrays r_entry, r_inscribed, r_min, "
        "void_area, area_nw, length_nw, length_ns (SI), status (int64).");
  m.def("section_corner_films", &section_corner_films, nb::arg("solids").none(),
        nb::arg("theta"), nb::arg("r").none(),
        "(area (T,3) m^2, wetted (T,3) m) of the wetting corners of T sections (rows as "
        "entry_radii, solids put counter-clockwise) at meniscus radius r (T,) m: corner k "
        "between solids k and k+1.");
}
