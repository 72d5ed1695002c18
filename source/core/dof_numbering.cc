#include <meltdem/core/dof_numbering.h>

#include <deal.II/distributed/tria.h>

#include <functional>

namespace MeltDEM
{
  namespace
  {
    /// Coarse cells in p4est's tree order on a distributed mesh, else in
    /// their order.
    template <int dim>
    std::vector<typename Triangulation<dim>::cell_iterator>
    coarse_cells_in_tree_order(const Triangulation<dim> &mesh)
    {
      std::vector<typename Triangulation<dim>::cell_iterator> coarse;
      for (const auto &cell : mesh.cell_iterators_on_level(0))
        coarse.push_back(cell);
      if (const auto *distributed =
            dynamic_cast<const parallel::distributed::Triangulation<dim> *>(
              &mesh))
        {
          const auto &tree_to_coarse =
            distributed->get_p4est_tree_to_coarse_cell_permutation();
          std::vector<typename Triangulation<dim>::cell_iterator> ordered;
          for (const auto c : tree_to_coarse)
            ordered.push_back(coarse[c]);
          return ordered;
        }
      return coarse;
    }

    /// New numbers for the indices of @p owned in the order @p visit meets
    /// them (visit(add) calls add(indices) cell by cell).
    std::vector<types::global_dof_index>
    numbers_in_visit_order(
      const IndexSet &owned,
      const std::function<void(
        const std::function<void(const std::vector<types::global_dof_index> &)>
          &)>        &visit)
    {
      std::vector<types::global_dof_index> new_number(
        owned.n_elements(),
        numbers::invalid_dof_index);
      // the rank's indices, in increasing order, handed out in visit order
      std::vector<types::global_dof_index> pool;
      pool.reserve(owned.n_elements());
      for (const auto i : owned)
        pool.push_back(i);
      std::size_t next = 0;
      visit([&](const std::vector<types::global_dof_index> &indices) {
        for (const auto i : indices)
          if (owned.is_element(i))
            {
              auto &n = new_number[owned.index_within_set(i)];
              if (n == numbers::invalid_dof_index)
                n = pool[next++];
            }
      });
      // indices on no visited cell (none expected) keep their order
      for (auto &n : new_number)
        if (n == numbers::invalid_dof_index)
          n = pool[next++];
      return new_number;
    }
  } // namespace



  template <int dim>
  void
  renumber_dofs_by_tree_order(DoFHandler<dim> &dof)
  {
    const Triangulation<dim> &mesh   = dof.get_triangulation();
    const auto                coarse = coarse_cells_in_tree_order(mesh);
    const unsigned int        n_cell = dof.get_fe().n_dofs_per_cell();
    const types::subdomain_id me     = mesh.locally_owned_subdomain();

    // active DoFs: owned active cells, depth first
    {
      std::vector<types::global_dof_index> indices(n_cell);
      const auto                           visit = [&](const auto &add) {
        std::function<void(const typename Triangulation<dim>::cell_iterator &)>
          descend = [&](const typename Triangulation<dim>::cell_iterator &c) {
            if (c->has_children())
              for (unsigned int k = 0; k < c->n_children(); ++k)
                descend(c->child(k));
            else if (me == numbers::invalid_subdomain_id ||
                     c->subdomain_id() == me)
              {
                typename DoFHandler<dim>::active_cell_iterator cell(&mesh,
                                                                    c->level(),
                                                                    c->index(),
                                                                    &dof);
                cell->get_dof_indices(indices);
                add(indices);
              }
          };
        for (const auto &c : coarse)
          descend(c);
      };
      dof.renumber_dofs(
        numbers_in_visit_order(dof.locally_owned_dofs(), visit));
    }

    // level DoFs: owned level cells of each level, depth first
    if (dof.has_level_dofs())
      for (unsigned int level = 0; level < mesh.n_global_levels(); ++level)
        {
          std::vector<types::global_dof_index> indices(n_cell);
          const auto                           visit = [&](const auto &add) {
            std::function<void(
              const typename Triangulation<dim>::cell_iterator &)>
              descend =
                [&](const typename Triangulation<dim>::cell_iterator &c) {
                  if (c->level() == int(level))
                    {
                      if (me == numbers::invalid_subdomain_id ||
                          c->level_subdomain_id() == me)
                        {
                          typename DoFHandler<dim>::level_cell_iterator
                            cell(&mesh, c->level(), c->index(), &dof);
                          cell->get_mg_dof_indices(indices);
                          add(indices);
                        }
                    }
                  else if (c->has_children())
                    for (unsigned int k = 0; k < c->n_children(); ++k)
                      descend(c->child(k));
                };
            for (const auto &c : coarse)
              descend(c);
          };
          dof.renumber_dofs(
            level,
            numbers_in_visit_order(dof.locally_owned_mg_dofs(level), visit));
        }
  }



  template void
  renumber_dofs_by_tree_order<2>(DoFHandler<2> &);
  template void
  renumber_dofs_by_tree_order<3>(DoFHandler<3> &);
} // namespace MeltDEM
