cmake_minimum_required(VERSION 3.18...3.31)
project(tetrapore LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.10 COMPONENTS Interpreter Development.Module REQUIRED)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)
find_package(Threads REQUIRED)

set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)

# The C++ core knows nothing of Python. Everything that includes CGAL lives in
# cpp/cgal and is the only part linked against CGAL (it needs -frounding-math;
# never build it with -ffast-math).
add_library(tetrapore_cgal STATIC
  cpp/cgal/regular_triangulation.cpp)
target_include_directories(tetrapore_cgal PUBLIC cpp)
target_link_libraries(tetrapore_cgal PRIVATE CGAL::CGAL)

add_library(tetrapore_core STATIC
  cpp/common/freed_memory.cpp
  cpp/packing/overlaps.cpp
  cpp/network/ball_polyhedron.cpp
  cpp/network/pore_geometry.cpp
  cpp/network/throat_geometry.cpp
  cpp/network/network_topology.cpp
  cpp/network/periodic_cells.cpp
  cpp/network/entry_radius.cpp
  cpp/network/pore_filling.cpp
  cpp/displacement/threshold_graph.cpp
  cpp/displacement/invasion_events.cpp
  cpp/displacement/reverse_trapping.cpp
  cpp/displacement/forward_trapping.cpp
  cpp/displacement/drainage.cpp
  cpp/displacement/imbibition.cpp
  cpp/flow/dual_centres.cpp
  cpp/flow/throat_shares.cpp
  cpp/flow/throat_fluxes.cpp
  cpp/flow/throat_lengths.cpp
  cpp/flow/csr_matrix.cpp
  cpp/flow/aggregation.cpp
  cpp/flow/chebyshev_smoother.cpp
  cpp/flow/dense_cholesky.cpp
  cpp/flow/laplacian_check.cpp
  cpp/flow/held_rows.cpp
  cpp/flow/amg_solver.cpp
  cpp/flow/worker_pool.cpp
  cpp/flow/pressure_system.cpp
  cpp/mechanics/pressure_loads.cpp
  cpp/mechanics/menisci.cpp
  cpp/mechanics/pendular_rings.cpp
  cpp/packing/loose_placement.cpp
  cpp/packing/force_biased.cpp
  cpp/packing/dem.cpp)
target_include_directories(tetrapore_core PUBLIC cpp)
target_link_libraries(tetrapore_core PUBLIC Threads::Threads)
target_compile_options(tetrapore_core PRIVATE -Wall -Wextra)

# NOMINSIZE: without it nanobind appends -Os, which wins over -O3.
nanobind_add_module(_core NOMINSIZE
  bindings/module.cpp
  bindings/export_packing.cpp
  bindings/export_network.cpp
  bindings/export_entry_radius.cpp
  bindings/export_drainage.cpp
  bindings/export_imbibition_thresholds.cpp
  bindings/export_flow.cpp
  bindings/export_flow_solver.cpp
  bindings/export_mechanics.cpp)
target_link_libraries(_core PRIVATE tetrapore_core tetrapore_cgal)
install(TARGETS _core LIBRARY DESTINATION tetrapore)
