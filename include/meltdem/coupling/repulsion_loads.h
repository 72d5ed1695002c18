#ifndef meltdem_coupling_repulsion_loads_h
#define meltdem_coupling_repulsion_loads_h

#include <meltdem/dem/particle_load_source.h>
#include <meltdem/dem/wall.h>

#include <memory>
#include <string>
#include <vector>

namespace MeltDEM::Coupling
{
  using namespace dealii;

  /**
   * A short-range repulsion between particles, and between a particle and
   * a DEM wall, that keeps a gap of about the range zeta open as the fluid
   * in a gap thinner than the mesh resolves would (the collision model of
   * Glowinski et al. 1999, Int. J. Multiphase Flow 25, 755, which the
   * resolved drafting-kissing-tumbling studies use):
   *   F_i = F_0 ((zeta - h) / zeta)^2 n   for 0 <= h < zeta,
   *   F_i = F_0 n                         for h < 0 (in contact the DEM's
   *                                       contact force takes over),
   * h the gap, n the unit normal from the partner (wall) to particle i,
   * F_0 = K W_max, W the buoyant weight |m - rho_f V| |g| of a particle
   * (the larger of the pair) and K the strength (buoyant weights at
   * contact). It is conservative (a potential of the gap), acts only along
   * n, and equal and opposite on a pair. Its stiffness at contact, 2 F_0 /
   * zeta, must be one the explicit DEM step follows: stiffness_number()
   * gives dt sqrt(k / m_e) for the stiffest pair. Pairs are searched among
   * the owned particles and the ghosts, which reach zeta only up to half
   * the DEM's skin. Units: N; lengths [m]. Runs before the held loads
   * (HeldLoads), which count it with the contact forces.
   */
  template <int dim>
  class RepulsionLoads : public DEM::ParticleLoadSource<dim>
  {
  public:
    /**
     * @p walls the DEM's (not owned), @p strength K, @p fluid_density rho_f
     * [kg/m^3], @p gravity g [m/s^2]. No force until set_range().
     */
    RepulsionLoads(const std::vector<std::unique_ptr<DEM::Wall<dim>>> &walls,
                   const double                                        strength,
                   const double          fluid_density,
                   const Tensor<1, dim> &gravity);

    /// The range zeta [m] (once the flow mesh is known).
    void
    set_range(const double range)
    {
      zeta = range;
    }

    /// The buoyant weight W [N] of owned particle @p i of @p p.
    double
    buoyant_weight(const DEM::ParticleStore<dim> &p,
                   const unsigned int             i) const;

    /**
     * dt sqrt(k / m_e) for the stiffest pair among the owned particles of
     * @p p with the DEM step @p dt [s]: k = 2 F_0 / zeta and m_e half the
     * particle's mass (a pair of equal particles; a wall pairs with the
     * whole mass, which is less stiff).
     */
    double
    stiffness_number(const DEM::ParticleStore<dim> &p, const double dt) const;

    double
    range() const
    {
      return zeta;
    }

    void
    add_loads(const DEM::ParticleStore<dim>   &particles,
              const double                     time,
              std::vector<RigidBodyLoad<dim>> &loads) override;

  private:
    const std::vector<std::unique_ptr<DEM::Wall<dim>>> &walls;
    double                                              zeta = 0;
    const double                                        strength;
    const double                                        fluid_density;
    const double                                        g;

    /// The magnitude F_0 ((zeta - h) / zeta)^2 for the gap @p h.
    double
    magnitude(const double F_0, const double h) const;
  };
} // namespace MeltDEM::Coupling

#endif
