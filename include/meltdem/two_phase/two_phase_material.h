#ifndef meltdem_two_phase_two_phase_material_h
#define meltdem_two_phase_two_phase_material_h

#include <meltdem/flow/material_field.h>
#include <meltdem/level_set/level_set_solver.h>

#include <deal.II/base/mg_level_object.h>
#include <deal.II/base/table.h>
#include <deal.II/lac/la_parallel_vector.h>

namespace MeltDEM::TwoPhase
{
  using namespace dealii;

  /// Density rho [kg/m^3] and dynamic viscosity mu [Pa s] of one phase.
  struct PhaseProperties
  {
    double density   = 1;
    double viscosity = 1;
  };

  /**
   * The flow's material from a conservative level set phi (phase 1 where
   * phi = 1): with the smoothed Heaviside H = min(max(phi, 0), 1),
   *   rho = rho_2 + (rho_1 - rho_2) H,   mu = mu_2 + (mu_1 - mu_2) H,
   * and the force per volume
   *   f = sigma kappa grad phi rho / rho_m + rho g   [N/m^3]
   * (continuum surface force, Brackbill, Kothe and Zemach, JCP 100 (1992)
   * 335, with the level set's projected curvature kappa; gravity g). The
   * density scaling rho / rho_m, rho_m = (rho_1 + rho_2) / 2, keeps the
   * jump sigma kappa across the profile (rho is linear in phi) but moves
   * the force to the heavy side, so that a light gas is not accelerated by
   * it (Brackbill et al., sec. 4; without it a metal pool under argon,
   * ratio 2500, blew up). The force acts where phi (1 - phi) > 1e-3 (the
   * profile to 6.9 eps from the interface, 99.9% of its weight). phi
   * and kappa are read at the flow solver's quadrature points from their
   * nodal values (the same mesh), on multigrid levels from
   * LevelSetSolver::level_solutions(). Call update() whenever the level set
   * (and, with surface tension, its curvature) changed, then the flow
   * solver's update_material().
   *
   * Balanced force (@p pressure_degree > 0): grad phi rho / rho_m is taken
   * as grad I_p G(phi), G(phi) = int_0^phi rho(s) / rho_m ds, I_p the nodal
   * interpolation onto the flow's pressure space Q_p of the cell. Where
   * kappa is constant the force is then a discrete pressure gradient, which
   * the pressure balances exactly: a drop at rest stays at rest, and what
   * moves it is the error of kappa alone (Zahedi, Kronbichler and Kreiss,
   * IJNMF 69 (2012) 1433, who take the level set's gradient in the pressure
   * space for this). @p pressure_degree = 0: grad phi of the level set's own
   * space.
   */
  template <int dim, int degree>
  class TwoPhaseMaterial : public Flow::MaterialField<dim>
  {
  public:
    TwoPhaseMaterial(const LevelSet::LevelSetSolver<dim, degree> &level_set,
                     const PhaseProperties                       &phase_1,
                     const PhaseProperties                       &phase_2,
                     const double          surface_tension,
                     const Tensor<1, dim> &gravity,
                     const unsigned int    pressure_degree = 0);

    /// Level values of phi (after the level set changed).
    void
    update();

    void
    reinit(const Quadrature<dim> &quadrature) override;

    void
    values(const typename Triangulation<dim>::cell_iterator &cell,
           const bool                                        level_cell,
           const std::vector<Point<dim>>                    &x,
           std::vector<double>                              &rho,
           std::vector<double>                              &mu) const override;

    bool
    has_force() const override;

    void
    force(const typename Triangulation<dim>::cell_iterator &cell,
          const std::vector<Point<dim>>                    &x,
          const std::vector<Tensor<2, dim>>                &inverse_jacobian,
          std::vector<Tensor<1, dim>>                      &f) const override;

    /// rho and mu of the smoothed Heaviside H of phi.
    std::pair<double, double>
    material(const double phi) const;

  private:
    using Vector = LinearAlgebra::distributed::Vector<double>;

    /// Nodal values of @p field on the (active or level) cell.
    void
    cell_values(const typename Triangulation<dim>::cell_iterator &cell,
                const bool                                        level_cell,
                const Vector                                     &field,
                std::vector<double>                              &local) const;

    const LevelSet::LevelSetSolver<dim, degree> &level_set;
    PhaseProperties                              phase_1, phase_2;
    double                                       sigma;
    Tensor<1, dim>                               gravity;
    double                                       mean_density;
    /// phi (1 - phi) above which the surface tension acts.
    static constexpr double band = 1e-3;
    /**
     * The interface's curvature at a point of the profile with level-set
     * value phi and field curvature kappa = -div n: -div n of the normal
     * field varies across the profile as k / (1 + k d / (dim - 1)) at the
     * distance d = eps ln((1 - phi) / phi) (a circle: 1/r), so that without
     * this a drop's force would not be a gradient even at exact normals.
     * Only with the balanced force (else kappa).
     */
    double
    interface_curvature(const double kappa, const double phi) const;

    /// G(phi) = int_0^phi rho(s) / rho_m ds of the clamped phi (G(1) = 1).
    double
    scaled_phase(const double phi) const;

    /// Degree of the pressure space of the balanced force (0: none).
    unsigned int pressure_degree;
    /// shape(q, j), shape_gradient(q, j): basis j at unit point q.
    Table<2, double>         shape;
    Table<2, Tensor<1, dim>> shape_gradient;
    /// Balanced force: the level-set basis j at the pressure space's support
    /// point s, support_shape(s, j), and the gradient of the pressure basis s
    /// at unit point q, pressure_gradient(q, s).
    Table<2, double>         support_shape;
    Table<2, Tensor<1, dim>> pressure_gradient;
    MGLevelObject<Vector>    levels;
  };
} // namespace MeltDEM::TwoPhase

#endif
