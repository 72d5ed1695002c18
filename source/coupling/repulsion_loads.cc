#include <meltdem/coupling/near_pairs.h>
#include <meltdem/coupling/repulsion_loads.h>
#include <meltdem/dem/particle_store.h>

#include <deal.II/base/numbers.h>

#include <algorithm>
#include <cmath>

namespace MeltDEM::Coupling
{
  template <int dim>
  RepulsionLoads<dim>::RepulsionLoads(
    const std::vector<std::unique_ptr<DEM::Wall<dim>>> &walls,
    const double                                        strength,
    const double                                        fluid_density,
    const Tensor<1, dim>                               &gravity)
    : walls(walls)
    , strength(strength)
    , fluid_density(fluid_density)
    , g(gravity.norm())
  {
  }



  template <int dim>
  double
  RepulsionLoads<dim>::buoyant_weight(const DEM::ParticleStore<dim> &p,
                                      const unsigned int             i) const
  {
    const double r = p.radius[i];
    // 2D: the DEM's disks have a thickness (their diameter if none is set)
    const double depth  = p.disk_thickness() > 0 ? p.disk_thickness() : 2 * r;
    const double volume = dim == 3 ? 4. / 3. * numbers::PI * r * r * r :
                                     numbers::PI * r * r * depth;
    return std::abs(1. / p.inverse_mass[i] - fluid_density * volume) * g;
  }



  template <int dim>
  double
  RepulsionLoads<dim>::stiffness_number(const DEM::ParticleStore<dim> &p,
                                        const double                   dt) const
  {
    double largest = 0;
    if (!(zeta > 0))
      return 0;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      {
        const double k = 2 * strength * buoyant_weight(p, i) / zeta;
        largest        = std::max(largest, k * 2 * p.inverse_mass[i]);
      }
    return dt * std::sqrt(largest);
  }



  template <int dim>
  double
  RepulsionLoads<dim>::magnitude(const double F_0, const double h) const
  {
    const double x = (zeta - std::max(h, 0.)) / zeta;
    return F_0 * x * x;
  }



  template <int dim>
  void
  RepulsionLoads<dim>::add_loads(const DEM::ParticleStore<dim> &p,
                                 const double,
                                 std::vector<RigidBodyLoad<dim>> &loads)
  {
    for_each_near_wall(p,
                       walls,
                       zeta,
                       [&](const unsigned int i,
                           const DEM::Wall<dim> &,
                           const Tensor<1, dim> &n,
                           const double          h) {
                         const double F_0 = strength * buoyant_weight(p, i);
                         loads[i].force += magnitude(F_0, h) * n;
                       });
    for_each_near_pair(p,
                       zeta,
                       [&](const unsigned int    i,
                           const unsigned int    j,
                           const Tensor<1, dim> &n,
                           const double          h) {
                         const double F_0 =
                           strength *
                           std::max(buoyant_weight(p, i), buoyant_weight(p, j));
                         loads[i].force += magnitude(F_0, h) * n;
                       });
  }



  template class RepulsionLoads<2>;
  template class RepulsionLoads<3>;
} // namespace MeltDEM::Coupling
