#ifndef meltdem_dem_brute_force_contacts_h
#define meltdem_dem_brute_force_contacts_h

#include <meltdem/dem/particle_store.h>
#include <meltdem/dem/wall.h>

#include <memory>
#include <utility>
#include <vector>

namespace MeltDEM::DEM
{
  /**
   * Test oracle for the contact detection: all pairs of owned particles
   * (ids, smaller first, sorted) whose gap |x_j - x_i| - R_i - R_j is below
   * @p gap, by checking every pair, O(N^2). Not used by the solver.
   */
  template <int dim>
  std::vector<std::pair<ParticleId, ParticleId>>
  brute_force_pairs(const ParticleStore<dim> &particles, const double gap = 0);

  /// The same for particle-wall contacts: (particle id, wall index), sorted.
  template <int dim>
  std::vector<std::pair<ParticleId, unsigned int>>
  brute_force_wall_contacts(
    const ParticleStore<dim>                      &particles,
    const std::vector<std::unique_ptr<Wall<dim>>> &walls,
    const double                                   gap = 0);
} // namespace MeltDEM::DEM

#endif
