// The one compiled module, tetrapore._core: one export function per area.
#include <nanobind/nanobind.h>

#include "common/freed_memory.h"

namespace nb = nanobind;

void export_flow_solver(nb::module_& m);
void export_entry_radius(nb::module_& m);
void export_drainage(nb::module_& m);
void export_flow(nb::module_& m);
void export_mechanics(nb::module_& m);
void export_network(nb::module_& m);
void export_packing(nb::module_& m);
void export_imbibition_thresholds(nb::module_& m);

NB_MODULE(_core, m) {
  m.doc() = "tetrapore's compiled kernels (private: use the tetrapore package)";
  export_packing(m);
  export_network(m);
  export_entry_radius(m);
  export_drainage(m);
  export_imbibition_thresholds(m);
  export_flow(m);
  export_flow_solver(m);
  export_mechanics(m);
  m.def("keep_freed_memory", &tetrapore::keep_freed_memory, nb::arg("keep"),
        "Begin (True) or end (False) a stretch of work during which freed memory stays "
        "with the process for reuse -> number of stretches under way");
}
