#include "cell_coefficients.h"

#include <deal.II/matrix_free/fe_evaluation.h>

#include "point_kernels.h"

namespace MeltDEM::Flow
{
  template <int dim, typename Number>
  template <int degree>
  void
  CellCoefficients<dim, Number>::fill(const MatrixFree<dim, Number> &mf,
                                      const unsigned int             dof_index,
                                      const double                   penalty,
                                      const MaterialField<dim>      &material,
                                      const ObstacleSet<dim>        &obstacles,
                                      const bool   level_cells,
                                      const double reaction)
  {
    FEEvaluation<dim, degree, degree + 1, dim, Number> phi(mf, dof_index);
    const unsigned int n_cells = mf.n_cell_batches(), n_q = phi.n_q_points;
    const bool         with_source = !level_cells;
    const bool         with_force  = with_source && material.has_force();
    rho.reinit(n_cells, n_q);
    mu.reinit(n_cells, n_q);
    sigma.reinit(n_cells, n_q);
    if (with_source)
      source.reinit(n_cells, n_q);
    force.reinit(with_force ? n_cells : 0, with_force ? n_q : 0);
    std::vector<unsigned int>   near;
    std::vector<Point<dim>>     x(n_q);
    std::vector<double>         density, viscosity;
    std::vector<Tensor<2, dim>> inverse_jacobian(n_q);
    std::vector<Tensor<1, dim>> field_force;
    for (unsigned int cell = 0; cell < n_cells; ++cell)
      {
        phi.reinit(cell);
        for (unsigned int v = 0; v < mf.n_active_entries_per_cell_batch(cell);
             ++v)
          {
            const auto dof_cell = mf.get_cell_iterator(cell, v, dof_index);
            const typename Triangulation<dim>::cell_iterator mesh_cell(
              &dof_cell->get_triangulation(),
              dof_cell->level(),
              dof_cell->index());
            for (unsigned int q = 0; q < n_q; ++q)
              x[q] = Kernels::lane_point<dim>(phi, q, v);
            material.values(mesh_cell, level_cells, x, density, viscosity);
            if (with_force)
              {
                for (unsigned int q = 0; q < n_q; ++q)
                  {
                    const auto jinv = phi.inverse_jacobian(q);
                    for (int d = 0; d < dim; ++d)
                      for (int e = 0; e < dim; ++e)
                        inverse_jacobian[q][d][e] = jinv[d][e][v];
                  }
                material.force(mesh_cell, x, inverse_jacobian, field_force);
                for (unsigned int q = 0; q < n_q; ++q)
                  for (int d = 0; d < dim; ++d)
                    force(cell, q)[d][v] = field_force[q][d];
              }
            obstacles.candidates(Kernels::lane_box<dim>(phi, v), near);
            for (unsigned int q = 0; q < n_q; ++q)
              {
                Tensor<1, dim> us;
                const double   chi =
                  near.empty() ? 0. : obstacles.mask(x[q], near, us);
                const double s    = density[q] * chi / penalty;
                rho(cell, q)[v]   = density[q];
                mu(cell, q)[v]    = viscosity[q];
                sigma(cell, q)[v] = s + density[q] * reaction;
                if (with_source)
                  for (int d = 0; d < dim; ++d)
                    source(cell, q)[d][v] =
                      s * us[d] + (with_force ? field_force[q][d] : 0.);
              }
          }
      }
  }



  template struct CellCoefficients<2, double>;
  template struct CellCoefficients<3, double>;
  template struct CellCoefficients<2, float>;
  template struct CellCoefficients<3, float>;
#define MELTDEM_INSTANTIATE(dim, Number, degree)             \
  template void CellCoefficients<dim, Number>::fill<degree>( \
    const MatrixFree<dim, Number> &,                         \
    const unsigned int,                                      \
    const double,                                            \
    const MaterialField<dim> &,                              \
    const ObstacleSet<dim> &,                                \
    const bool,                                              \
    const double);
  MELTDEM_INSTANTIATE(2, double, 2)
  MELTDEM_INSTANTIATE(2, double, 3)
  MELTDEM_INSTANTIATE(3, double, 2)
  MELTDEM_INSTANTIATE(3, double, 3)
  MELTDEM_INSTANTIATE(2, float, 2)
  MELTDEM_INSTANTIATE(2, float, 3)
  MELTDEM_INSTANTIATE(3, float, 2)
  MELTDEM_INSTANTIATE(3, float, 3)
#undef MELTDEM_INSTANTIATE
} // namespace MeltDEM::Flow
