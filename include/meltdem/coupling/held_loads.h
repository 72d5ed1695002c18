#ifndef meltdem_coupling_held_loads_h
#define meltdem_coupling_held_loads_h

#include <meltdem/core/rigid_body.h>
#include <meltdem/dem/particle_load_source.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>

#include <unordered_map>
#include <vector>

namespace MeltDEM::Coupling
{
  using namespace dealii;

  /// What the flow gave one particle for the next DEM interval.
  template <int dim>
  struct HeldLoad
  {
    RigidBodyLoad<dim> load;
    /// the particle's acceleration as the last flow step saw it (BDF2 of
    /// its velocities at the flow steps) [m/s^2]
    Tensor<1, dim> reference_acceleration;
  };

  /**
   * The hydrodynamic loads of the last flow step, held over the DEM's
   * sub-steps of the next interval, keyed by particle id, with a virtual
   * mass that makes the explicit exchange stable at low density ratios.
   *
   * The flow's load answers the particle's acceleration one flow step late
   * (the fluid around it is accelerated by the obstacle of the previous
   * step): about -m_a a^{n-1} with the added mass m_a = C_a rho_f V. Held
   * explicitly, this makes the exchange unstable once m_a exceeds about
   * the particle's mass. With a virtual mass m_v = c_v rho_f V the
   * particle moves as
   *   (m + m_v) a = F_c + m g + F_h + m_v a_ref,
   * a_ref the lagged acceleration: the lagged parts cancel (exactly for
   * m_v = m_a), steady states are unchanged (a = a_ref = 0), and the
   * amplification of the lag is (m_v - m_a) / (m + m_v) instead of
   * -m_a / m. Since the DEM integrates with the mass m, the external load
   * handed to it is
   *   F_ext = (m (F_h + m_v a_ref) - m_v (F_c + m g)) / (m + m_v),
   * F_c the contact forces of the same evaluation (the load source runs
   * after them). c_v = 0 gives F_ext = F_h.
   *
   * A particle that moves to another rank during the sub-steps takes its
   * load along: after every sub-step the loads of the particles a rank no
   * longer owns are gathered (one collective of those entries only;
   * usually none) and taken by their new owners.
   */
  template <int dim>
  class HeldLoads : public DEM::ParticleLoadSource<dim>
  {
  public:
    /// @p virtual_mass c_v, @p fluid_density rho_f, @p gravity g (of the
    /// DEM), @p disk_thickness the 2D disks' (0: their diameter).
    HeldLoads(const MPI_Comm        comm,
              const double          virtual_mass,
              const double          fluid_density,
              const Tensor<1, dim> &gravity,
              const double          disk_thickness);

    /// The loads of the particles @p ids (this rank's owned ones).
    void
    set(const std::vector<BodyId> &ids, const std::vector<HeldLoad<dim>> &held);

    /// Collective: called by the DEM on every rank at every sub-step.
    void
    add_loads(const DEM::ParticleStore<dim>   &particles,
              const double                     time,
              std::vector<RigidBodyLoad<dim>> &loads) override;

  private:
    MPI_Comm                                  comm;
    double                                    virtual_mass, fluid_density;
    Tensor<1, dim>                            gravity;
    double                                    disk_thickness;
    std::unordered_map<BodyId, HeldLoad<dim>> held;
  };
} // namespace MeltDEM::Coupling

#endif
