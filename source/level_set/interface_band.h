#ifndef meltdem_level_set_interface_band_h
#define meltdem_level_set_interface_band_h

#include <deal.II/distributed/tria.h>

#include <vector>

namespace MeltDEM::LevelSet
{
  using namespace dealii;

  /**
   * Widen a mark on the active cells of @p mesh by @p layers cell layers:
   * each layer gives every locally owned cell the largest mark of the cells
   * that share a vertex with it (hanging vertices included). @p marks is
   * indexed by active_cell_index(); on entry it holds the locally owned
   * cells' marks, on return those of the locally owned and the ghost cells
   * (exchanged after every layer, so the widening does not stop at rank
   * boundaries). Collective; with @p layers = 0 it only fills the ghosts.
   */
  template <int dim>
  void
  widen_cell_marks(const parallel::distributed::Triangulation<dim> &mesh,
                   std::vector<unsigned char>                      &marks,
                   const unsigned int                               layers);
} // namespace MeltDEM::LevelSet

#endif
