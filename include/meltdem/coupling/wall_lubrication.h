#ifndef meltdem_coupling_wall_lubrication_h
#define meltdem_coupling_wall_lubrication_h

#include <meltdem/dem/particle_load_source.h>
#include <meltdem/dem/wall.h>

#include <memory>
#include <vector>

namespace MeltDEM::Coupling
{
  using namespace dealii;

  /**
   * Lubrication between a sphere and a wall below the flow mesh's
   * resolution: the fluid in a gap h much thinner than the sphere resists
   * its approach with F = -6 pi mu R^2 v_n / h n (Brenner 1961, the leading
   * term for h << R), v_n = (v - v_wall) . n the normal velocity, n the
   * wall's normal. The mesh resolves the gap down to about a cell, so only
   * the part below the range h_c is added (Kempe and Froehlich 2012):
   *   F = -6 pi mu R^2 v_n (1 / h_e - 1 / h_c) n   for h < h_c,
   * h_e = max(h, h_min): at the roughness h_min (and in contact) the force
   * stays at its value there; the DEM's contact takes over. h_min is raised
   * where the explicit DEM step could not follow the damping it gives
   * (6 pi mu R^2 dt / (h_e m) <= 1). Units: N; mu [Pa s], lengths [m].
   * Run before the held hydrodynamic loads (HeldLoads), which count it
   * with the contact forces. 3D only (spheres).
   */
  template <int dim>
  class WallLubrication : public DEM::ParticleLoadSource<dim>
  {
  public:
    /// @p walls the DEM's (not owned), @p viscosity mu [Pa s].
    WallLubrication(const std::vector<std::unique_ptr<DEM::Wall<dim>>> &walls,
                    const double viscosity);

    /**
     * The range h_c [m], the roughness h_min as a fraction of the radius,
     * the DEM step dt [s] (for the stability floor).
     */
    void
    set(const double range, const double roughness, const double dt);

    /// The smallest gap h_e the force uses for a sphere of @p radius and
    /// @p mass [m] (the roughness or the stability floor).
    double
    smallest_gap(const double radius, const double mass) const;

    void
    add_loads(const DEM::ParticleStore<dim>   &particles,
              const double                     time,
              std::vector<RigidBodyLoad<dim>> &loads) override;

  private:
    const std::vector<std::unique_ptr<DEM::Wall<dim>>> &walls;
    double                                              viscosity;
    double                                              range     = 0;
    double                                              roughness = 0;
    double                                              dt        = 0;
  };
} // namespace MeltDEM::Coupling

#endif
