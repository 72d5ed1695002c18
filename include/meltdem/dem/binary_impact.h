#ifndef meltdem_dem_binary_impact_h
#define meltdem_dem_binary_impact_h

#include <meltdem/dem/contact_properties.h>

namespace MeltDEM::DEM
{
  /// What one head-on impact did (see measure_binary_impact()).
  struct BinaryImpact
  {
    double        max_force   = 0; ///< largest contact force [N]
    double        max_overlap = 0; ///< largest overlap [m]
    double        duration    = 0; ///< contact time, crossings interpolated [s]
    double        restitution = 0; ///< separation / approach speed
    unsigned long steps       = 0;
  };

  /**
   * Head-on impact, no gravity, of particle 0 (radius r0, material 0) on
   * particle 1 (radius r1) or, for r1 = 0, on a plane wall of material 0, at
   * relative normal speed v with time step dt; run until the particles have
   * separated and no force acts. The particles start @p initial_gap apart
   * (default 1e-3 r0); shifting it moves the contact relative to the step
   * grid. Used by the verification tests and the error-against-time-step
   * benchmark.
   */
  template <int dim>
  BinaryImpact
  measure_binary_impact(const ContactProperties &properties,
                        const double             r0,
                        const double             r1,
                        const double             v,
                        const double             dt,
                        const double             initial_gap = 0);
} // namespace MeltDEM::DEM

#endif
