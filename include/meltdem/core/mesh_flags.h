#ifndef meltdem_core_mesh_flags_h
#define meltdem_core_mesh_flags_h

#include <deal.II/distributed/tria.h>

namespace MeltDEM
{
  /**
   * Whether the refine and coarsen flags on @p mesh change it. Applies the
   * mesh's smoothing to the flags first (prepare_coarsening_and_refinement():
   * a family coarsens only if all its children are flagged and the level
   * difference at vertices allows it, across ranks), then looks for a flag
   * left on any rank. A pass whose flags the smoothing removes in full
   * leaves the mesh as it is, so a caller neither executes nor counts it.
   * Collective.
   */
  template <int dim>
  bool
  flags_change_mesh(dealii::parallel::distributed::Triangulation<dim> &mesh);
} // namespace MeltDEM

#endif
