#ifndef meltdem_core_dof_numbering_h
#define meltdem_core_dof_numbering_h

#include <deal.II/dofs/dof_handler.h>

namespace MeltDEM
{
  using namespace dealii;

  /**
   * Number the degrees of freedom of @p dof (the active ones and, if
   * distributed, those of every multigrid level) in the order in which a
   * depth-first walk of the refinement trees meets them: coarse cells in
   * p4est's tree order, children in their order. deal.II numbers them in the
   * order its cells are stored, which depends on the history of the mesh
   * (a mesh refined and coarsened over a run is stored differently from the
   * same mesh loaded from a checkpoint). With this numbering every sum over
   * the DoFs runs in the same order for the same mesh, so that a restarted
   * run continues bit for bit. Each rank keeps its range of indices
   * (collective on distributed meshes).
   */
  template <int dim>
  void
  renumber_dofs_by_tree_order(DoFHandler<dim> &dof);
} // namespace MeltDEM

#endif
