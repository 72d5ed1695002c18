#ifndef meltdem_flow_schaefer_turek_2d1_h
#define meltdem_flow_schaefer_turek_2d1_h

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <memory>

/**
 * The Schaefer-Turek 2D-1 benchmark (Re = 20, steady) on deal.II's
 * GridGenerator::channel_with_cylinder (colorized: inflow id 0, outflow 1,
 * cylinder 2, channel walls 3): inflow profile, boundary conditions, the
 * evaluated quantities and their fine-grid reference values
 * (../shared/reference/validation.md). Shared by the ctest case and the
 * benchmark.
 */
namespace MeltDEM::Flow::SchaeferTurek2D1
{
  /// Channel height H [m], peak inflow speed U_m [m/s], mean speed
  /// U = 2 U_m / 3 [m/s], cylinder diameter D [m].
  constexpr double height = 0.41, peak_velocity = 0.3, mean_velocity = 0.2,
                   diameter = 0.1;

  /// Fine-grid reference values of c_D, c_L and dp [Pa].
  constexpr double reference_drag                = 5.57953523384,
                   reference_lift                = 0.010618948146,
                   reference_pressure_difference = 0.11752016697;

  /// Inflow u = (4 U_m y (H - y) / H^2, 0) [m/s].
  class Inflow : public dealii::Function<2>
  {
  public:
    Inflow()
      : dealii::Function<2>(2)
    {
    }
    double
    value(const dealii::Point<2> &x, const unsigned int c) const override
    {
      return c == 0 ?
               4 * peak_velocity * x[1] * (height - x[1]) / (height * height) :
               0.;
    }
  };

  /// The parabolic inflow on id 0, no slip on the cylinder (2) and the
  /// walls (3); id 1 stays a do-nothing outflow.
  template <typename Solver>
  void
  set_boundary_conditions(Solver &solver)
  {
    solver.set_dirichlet(0, std::make_shared<Inflow>());
    for (const unsigned int id : {2u, 3u})
      solver.set_dirichlet(id,
                           std::make_shared<dealii::Functions::ZeroFunction<2>>(
                             2));
  }

  /// c_D, c_L (2 F / (rho U^2 D), rho = 1) and dp = p(0.15, 0.2) -
  /// p(0.25, 0.2) of the solver's current state.
  struct Coefficients
  {
    double drag, lift, pressure_difference;
  };

  template <typename Solver>
  Coefficients
  coefficients(const Solver &solver)
  {
    const dealii::Tensor<1, 2> F = solver.boundary_force(2);
    const double scale = 2 / (mean_velocity * mean_velocity * diameter);
    return {scale * F[0],
            scale * F[1],
            solver.pressure_at(dealii::Point<2>(0.15, 0.2)) -
              solver.pressure_at(dealii::Point<2>(0.25, 0.2))};
  }
} // namespace MeltDEM::Flow::SchaeferTurek2D1

#endif
