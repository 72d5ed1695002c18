#ifndef meltdem_core_mesh_limits_h
#define meltdem_core_mesh_limits_h

#include <deal.II/distributed/tria.h>

#include <string>

#include <mpi.h>

namespace MeltDEM
{
  /**
   * The least memory a matrix-free mesh solver takes per active cell
   * [bytes]: degrees of freedom times the vectors of the solver (a Krylov
   * basis, time history, multigrid levels) and the cell's mesh data. A lower
   * bound, so that a mesh refused by it could never have run: the transient
   * Q2/Q1 flow of a box measured 15 kB per cell in 2D (refinements 6 to 8)
   * and 40 kB in 3D (refinements 3 to 5), peak resident memory.
   */
  constexpr double min_bytes_per_cell_2d = 1e3, min_bytes_per_cell_3d = 4e3;

  /// Physical memory [bytes] of the machines the ranks of @p comm run on
  /// (each node counted once; collective).
  double
  physical_memory(const MPI_Comm comm);

  /**
   * Refuse (InputError naming @p where) a mesh whose @p n_cells active cells
   * (estimated before it is built: coarse cells times 2^(dim refinements))
   * would need more than the physical memory of the ranks' machines, at
   * the lower bound min_bytes_per_cell_2d / _3d per cell. Collective.
   */
  void
  check_mesh_memory(const double       n_cells,
                    const int          dim,
                    const std::string &where,
                    const MPI_Comm     comm);

  /**
   * check_mesh_memory() for the refinement flagged on @p mesh, before
   * execute_coarsening_and_refinement(): the active cells plus 2^dim - 1 per
   * cell flagged for refinement (coarsening flags not subtracted; the 2:1
   * balance may add a few cells more). For the local refinement of a scene
   * (around an interface or obstacles), whose cell count is not known before
   * its flags are. Collective.
   */
  template <int dim>
  void
  check_flagged_mesh_memory(
    const dealii::parallel::distributed::Triangulation<dim> &mesh,
    const std::string                                       &where);
} // namespace MeltDEM

#endif
