#ifndef meltdem_core_mesh_flags_h
#define meltdem_core_mesh_flags_h

#include <deal.II/distributed/tria.h>

#include <string>

namespace MeltDEM
{
  /**
   * Whether the refine and coarsen flags on @p mesh change it. Applies the
   * mesh's smoothing to the flags first (prepare_coarsening_and_refinement():
   * a family coarsens only if all its children are flagged and the level
   * difference at vertices allows it, across ranks), then looks for a flag
   * left on any rank. A pass whose flags the smoothing removes in full
   * leaves the mesh as it is, so a caller neither executes nor counts it.
   * A change that would make more cells than the machines can hold is
   * refused (check_flagged_mesh_memory(), InputError naming @p where), so
   * that an adaptation during a run stops with a message before it runs out
   * of memory. Collective.
   */
  template <int dim>
  bool
  flags_change_mesh(dealii::parallel::distributed::Triangulation<dim> &mesh,
                    const std::string                                 &where);
} // namespace MeltDEM

#endif
