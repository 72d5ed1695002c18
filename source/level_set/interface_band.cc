#include "interface_band.h"

#include <deal.II/grid/grid_tools.h>

#include <algorithm>

namespace MeltDEM::LevelSet
{
  namespace
  {
    template <int dim>
    void
    marks_to_ghosts(const parallel::distributed::Triangulation<dim> &mesh,
                    std::vector<unsigned char>                      &marks)
    {
      using Cell = typename Triangulation<dim>::active_cell_iterator;
      GridTools::exchange_cell_data_to_ghosts<unsigned char,
                                              Triangulation<dim>>(
        mesh,
        [&](const Cell &cell) { return marks[cell->active_cell_index()]; },
        [&](const Cell &cell, const unsigned char &mark) {
          marks[cell->active_cell_index()] = mark;
        });
    }
  } // namespace



  template <int dim>
  void
  widen_cell_marks(const parallel::distributed::Triangulation<dim> &mesh,
                   std::vector<unsigned char>                      &marks,
                   const unsigned int                               layers)
  {
    marks_to_ghosts(mesh, marks);
    if (layers == 0)
      return;
    const auto cells_at_vertex = GridTools::vertex_to_cell_map(mesh);
    std::vector<unsigned char> widened;
    for (unsigned int layer = 0; layer < layers; ++layer)
      {
        widened = marks;
        for (const auto &cell : mesh.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              unsigned char &mark = widened[cell->active_cell_index()];
              for (const unsigned int v : cell->vertex_indices())
                for (const auto &other : cells_at_vertex[cell->vertex_index(v)])
                  if (!other->is_artificial())
                    mark = std::max(mark, marks[other->active_cell_index()]);
            }
        marks.swap(widened);
        marks_to_ghosts(mesh, marks);
      }
  }



  template void
  widen_cell_marks<2>(const parallel::distributed::Triangulation<2> &,
                      std::vector<unsigned char> &,
                      const unsigned int);
  template void
  widen_cell_marks<3>(const parallel::distributed::Triangulation<3> &,
                      std::vector<unsigned char> &,
                      const unsigned int);
} // namespace MeltDEM::LevelSet
