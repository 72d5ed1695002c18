#include <meltdem/two_phase/two_phase_material.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe.h>
#include <deal.II/fe/fe_q.h>

#include <algorithm>

namespace MeltDEM::TwoPhase
{
  template <int dim, int degree>
  TwoPhaseMaterial<dim, degree>::TwoPhaseMaterial(
    const LevelSet::LevelSetSolver<dim, degree> &level_set,
    const PhaseProperties                       &phase_1,
    const PhaseProperties                       &phase_2,
    const double                                 surface_tension,
    const Tensor<1, dim>                        &gravity,
    const unsigned int                           pressure_degree)
    : level_set(level_set)
    , phase_1(phase_1)
    , phase_2(phase_2)
    , sigma(surface_tension)
    , gravity(gravity)
    , mean_density(0.5 * (phase_1.density + phase_2.density))
    , pressure_degree(pressure_degree)
  {
  }

  template <int dim, int degree>
  void
  TwoPhaseMaterial<dim, degree>::update()
  {
    level_set.level_solutions(levels);
  }

  template <int dim, int degree>
  void
  TwoPhaseMaterial<dim, degree>::reinit(const Quadrature<dim> &quadrature)
  {
    const auto        &fe  = level_set.dof_handler().get_fe();
    const unsigned int n_q = quadrature.size(), n = fe.n_dofs_per_cell();
    shape.reinit(n_q, n);
    shape_gradient.reinit(n_q, n);
    for (unsigned int q = 0; q < n_q; ++q)
      for (unsigned int j = 0; j < n; ++j)
        {
          shape(q, j)          = fe.shape_value(j, quadrature.point(q));
          shape_gradient(q, j) = fe.shape_grad(j, quadrature.point(q));
        }
    if (pressure_degree == 0)
      return;
    const FE_Q<dim>                pressure(pressure_degree);
    const std::vector<Point<dim>> &support = pressure.get_unit_support_points();
    support_shape.reinit(support.size(), n);
    for (unsigned int i = 0; i < support.size(); ++i)
      for (unsigned int j = 0; j < n; ++j)
        support_shape(i, j) = fe.shape_value(j, support[i]);
    pressure_gradient.reinit(n_q, support.size());
    for (unsigned int q = 0; q < n_q; ++q)
      for (unsigned int i = 0; i < support.size(); ++i)
        pressure_gradient(q, i) = pressure.shape_grad(i, quadrature.point(q));
  }

  template <int dim, int degree>
  double
  TwoPhaseMaterial<dim, degree>::interface_curvature(const double kappa,
                                                     const double phi) const
  {
    if (pressure_degree == 0)
      return kappa;
    // distance from the interface of the profile phi = 1/(1 + exp(d/eps))
    const double p = std::clamp(phi, 1e-12, 1. - 1e-12);
    const double d = level_set.epsilon() * std::log((1. - p) / p);
    // kappa = -div n at distance d of an interface of curvature k: each of
    // the dim - 1 principal radii grows by d
    const double shrink = 1. - kappa * d / (dim - 1);
    return shrink > 0.5 ? kappa / shrink : 2. * kappa;
  }

  template <int dim, int degree>
  double
  TwoPhaseMaterial<dim, degree>::scaled_phase(const double phi) const
  {
    const double h = std::clamp(phi, 0., 1.);
    return (phase_2.density * h +
            0.5 * (phase_1.density - phase_2.density) * h * h) /
           mean_density;
  }

  template <int dim, int degree>
  std::pair<double, double>
  TwoPhaseMaterial<dim, degree>::material(const double phi) const
  {
    const double h = std::clamp(phi, 0., 1.);
    return {phase_2.density + (phase_1.density - phase_2.density) * h,
            phase_2.viscosity + (phase_1.viscosity - phase_2.viscosity) * h};
  }

  template <int dim, int degree>
  void
  TwoPhaseMaterial<dim, degree>::cell_values(
    const typename Triangulation<dim>::cell_iterator &cell,
    const bool                                        level_cell,
    const Vector                                     &field,
    std::vector<double>                              &local) const
  {
    const DoFHandler<dim>               &dof = level_set.dof_handler();
    std::vector<types::global_dof_index> indices(
      dof.get_fe().n_dofs_per_cell());
    const typename DoFHandler<dim>::cell_iterator
      dof_cell(&cell->get_triangulation(), cell->level(), cell->index(), &dof);
    if (level_cell)
      dof_cell->get_mg_dof_indices(indices);
    else
      dof_cell->get_dof_indices(indices);
    local.resize(indices.size());
    for (unsigned int j = 0; j < indices.size(); ++j)
      local[j] = field(indices[j]);
  }

  template <int dim, int degree>
  void
  TwoPhaseMaterial<dim, degree>::values(
    const typename Triangulation<dim>::cell_iterator &cell,
    const bool                                        level_cell,
    const std::vector<Point<dim>>                    &x,
    std::vector<double>                              &rho,
    std::vector<double>                              &mu) const
  {
    AssertDimension(x.size(), shape.size(0));
    AssertThrow(!level_cell || levels.max_level() + 1 ==
                                 cell->get_triangulation().n_global_levels(),
                ExcMessage("TwoPhaseMaterial: update() after the level set "
                           "or the mesh changed"));
    std::vector<double> local;
    cell_values(cell,
                level_cell,
                level_cell ? levels[cell->level()] : level_set.solution(),
                local);
    rho.resize(x.size());
    mu.resize(x.size());
    for (unsigned int q = 0; q < x.size(); ++q)
      {
        double phi = 0;
        for (unsigned int j = 0; j < local.size(); ++j)
          phi += shape(q, j) * local[j];
        std::tie(rho[q], mu[q]) = material(phi);
      }
  }

  template <int dim, int degree>
  bool
  TwoPhaseMaterial<dim, degree>::has_force() const
  {
    return sigma != 0 || gravity.norm() > 0;
  }

  template <int dim, int degree>
  void
  TwoPhaseMaterial<dim, degree>::force(
    const typename Triangulation<dim>::cell_iterator &cell,
    const std::vector<Point<dim>>                    &x,
    const std::vector<Tensor<2, dim>>                &inverse_jacobian,
    std::vector<Tensor<1, dim>>                      &f) const
  {
    std::vector<double> phi_local, kappa_local;
    cell_values(cell, false, level_set.solution(), phi_local);
    if (sigma != 0)
      cell_values(cell, false, level_set.curvature(), kappa_local);
    // balanced force: G(phi) at the pressure space's support points
    std::vector<double> scaled(support_shape.size(0));
    if (sigma != 0 && pressure_degree > 0)
      for (unsigned int i = 0; i < scaled.size(); ++i)
        {
          double phi = 0;
          for (unsigned int j = 0; j < phi_local.size(); ++j)
            phi += support_shape(i, j) * phi_local[j];
          scaled[i] = scaled_phase(phi);
        }
    f.resize(x.size());
    for (unsigned int q = 0; q < x.size(); ++q)
      {
        double         phi = 0, kappa = 0;
        Tensor<1, dim> unit_gradient;
        for (unsigned int j = 0; j < phi_local.size(); ++j)
          {
            phi += shape(q, j) * phi_local[j];
            unit_gradient += shape_gradient(q, j) * phi_local[j];
            if (sigma != 0)
              kappa += shape(q, j) * kappa_local[j];
          }
        // inverse_jacobian = J^{-T}: grad phi = J^{-T} grad_unit phi
        const double rho = material(phi).first;
        f[q]             = rho * gravity;
        // density-scaled, and only inside the profile band: outside it
        // the curvature of noise in phi is meaningless (and in a light gas
        // would accelerate it without bound)
        if (sigma != 0 && phi * (1. - phi) > band)
          {
            Tensor<1, dim> scaled_gradient; // of rho / rho_m grad phi
            if (pressure_degree > 0)
              for (unsigned int i = 0; i < scaled.size(); ++i)
                scaled_gradient += pressure_gradient(q, i) * scaled[i];
            else
              scaled_gradient = rho / mean_density * unit_gradient;
            f[q] += sigma * interface_curvature(kappa, phi) *
                    (inverse_jacobian[q] * scaled_gradient);
          }
      }
  }

  template class TwoPhaseMaterial<2, 1>;
  template class TwoPhaseMaterial<2, 2>;
  template class TwoPhaseMaterial<3, 1>;
  template class TwoPhaseMaterial<3, 2>;
} // namespace MeltDEM::TwoPhase
