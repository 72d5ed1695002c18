#include <meltdem/coupling/wall_lubrication.h>
#include <meltdem/dem/particle_store.h>

#include <deal.II/base/numbers.h>

#include <algorithm>

namespace MeltDEM::Coupling
{
  template <int dim>
  WallLubrication<dim>::WallLubrication(
    const std::vector<std::unique_ptr<DEM::Wall<dim>>> &walls,
    const double                                        viscosity)
    : walls(walls)
    , viscosity(viscosity)
  {
  }



  template <int dim>
  void
  WallLubrication<dim>::set(const double range_,
                            const double roughness_,
                            const double dt_)
  {
    range     = range_;
    roughness = roughness_;
    dt        = dt_;
  }



  template <int dim>
  double
  WallLubrication<dim>::smallest_gap(const double radius,
                                     const double mass) const
  {
    // the damping coefficient c = 6 pi mu R^2 / h_e must keep c dt / m <= 1
    const double stable =
      6 * numbers::PI * viscosity * radius * radius * dt / mass;
    return std::max(roughness * radius, stable);
  }



  template <int dim>
  void
  WallLubrication<dim>::add_loads(const DEM::ParticleStore<dim> &particles,
                                  const double,
                                  std::vector<RigidBodyLoad<dim>> &loads)
  {
    if (range <= 0)
      return;
    for (unsigned int i = 0; i < particles.n_owned(); ++i)
      {
        const double R = particles.radius[i];
        for (const auto &wall : walls)
          {
            Tensor<1, dim> n;
            const double   h = wall->distance(particles.position[i], n) - R;
            if (!(h < range))
              continue;
            const Point<dim> touching = particles.position[i] - R * n;
            const double     v_n =
              (particles.velocity[i] - wall->velocity_at(touching)) * n;
            const double h_e =
              std::max(h, smallest_gap(R, 1. / particles.inverse_mass[i]));
            if (h_e >= range)
              continue;
            loads[i].force -= 6 * numbers::PI * viscosity * R * R * v_n *
                              (1 / h_e - 1 / range) * n;
          }
      }
  }



  template class WallLubrication<2>;
  template class WallLubrication<3>;
} // namespace MeltDEM::Coupling
