#include <meltdem/level_set/capillary_force.h>

#include <deal.II/numerics/fe_field_function.h>

namespace MeltDEM::LevelSet
{
  template <int dim, int degree>
  class CapillaryForce<dim, degree>::Fields
  {
  public:
    using FieldFunction =
      Functions::FEFieldFunction<dim,
                                 LinearAlgebra::distributed::Vector<double>>;
    explicit Fields(const LevelSetSolver<dim, degree> &ls)
      : phi(ls.dof_handler(), ls.solution(), ls.mapping())
      , kappa(ls.dof_handler(), ls.curvature(), ls.mapping())
    {
    }
    FieldFunction phi, kappa;
  };

  template <int dim, int degree>
  CapillaryForce<dim, degree>::CapillaryForce(
    const LevelSetSolver<dim, degree> &level_set,
    const double                       surface_tension)
    : Function<dim>(dim)
    , sigma(surface_tension)
    , fields(std::make_unique<Fields>(level_set))
  {
  }

  template <int dim, int degree>
  CapillaryForce<dim, degree>::~CapillaryForce() = default;

  template <int dim, int degree>
  void
  CapillaryForce<dim, degree>::vector_value(const Point<dim> &x,
                                            Vector<double>   &f) const
  {
    const Tensor<1, dim> g = fields->phi.gradient(x);
    const double         k = fields->kappa.value(x);
    for (int d = 0; d < dim; ++d)
      f[d] = sigma * k * g[d];
  }

  template <int dim, int degree>
  double
  CapillaryForce<dim, degree>::value(const Point<dim>  &x,
                                     const unsigned int component) const
  {
    return sigma * fields->kappa.value(x) * fields->phi.gradient(x)[component];
  }

  template class CapillaryForce<2, 1>;
  template class CapillaryForce<2, 2>;
  template class CapillaryForce<3, 1>;
  template class CapillaryForce<3, 2>;
} // namespace MeltDEM::LevelSet
