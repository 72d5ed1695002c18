#ifndef meltdem_level_set_capillary_force_h
#define meltdem_level_set_capillary_force_h

#include <meltdem/level_set/level_set_solver.h>

#include <deal.II/base/function.h>

#include <memory>

namespace MeltDEM::LevelSet
{
  /**
   * Continuum surface force (Brackbill, Kothe and Zemach, J. Comput. Phys.
   * 100 (1992) 335) of a conservative level set as a force per volume:
   *   f = sigma kappa grad phi   [N/m^3]
   * (grad phi points into phase 1 and integrates to the interface normal
   * across the profile, kappa > 0 for a drop of phase 1: the force pushes
   * into the drop, whose pressure rises by sigma kappa). Uses the curvature
   * of LevelSetSolver::compute_normal_and_curvature() (call it first) and
   * reads phi and kappa point by point (FEFieldFunction with a cell hint):
   * for steady checks and small meshes, not yet for time stepping at scale.
   */
  template <int dim, int degree>
  class CapillaryForce : public Function<dim>
  {
  public:
    CapillaryForce(const LevelSetSolver<dim, degree> &level_set,
                   const double                       surface_tension);
    ~CapillaryForce() override;

    void
    vector_value(const Point<dim> &x, Vector<double> &f) const override;

    double
    value(const Point<dim> &x, const unsigned int component) const override;

  private:
    class Fields;
    const double            sigma;
    std::unique_ptr<Fields> fields;
  };
} // namespace MeltDEM::LevelSet

#endif
