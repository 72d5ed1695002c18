#ifndef meltdem_dem_particle_load_source_h
#define meltdem_dem_particle_load_source_h

#include <meltdem/core/rigid_body.h>
#include <meltdem/dem/particle_store.h>

#include <vector>

namespace MeltDEM::DEM
{
  /**
   * An outside model that puts loads on the particles (the flow solver's
   * hydrodynamic forces, a prescribed field). Called once per DEM step, after
   * the particles have moved to t + dt and before the second half step, so
   * that the loads enter the same step as the contact forces.
   */
  template <int dim>
  class ParticleLoadSource
  {
  public:
    virtual ~ParticleLoadSource() = default;

    /**
     * Add the loads at @p time to @p loads, indexed like the owned particles
     * of @p particles (use particles.id[i] to identify particle i; indices
     * change when the store is sorted).
     */
    virtual void
    add_loads(const ParticleStore<dim>        &particles,
              const double                     time,
              std::vector<RigidBodyLoad<dim>> &loads) = 0;
  };
} // namespace MeltDEM::DEM

#endif
