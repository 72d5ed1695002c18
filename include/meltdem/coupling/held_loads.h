#ifndef meltdem_coupling_held_loads_h
#define meltdem_coupling_held_loads_h

#include <meltdem/core/rigid_body.h>
#include <meltdem/core/tensor_utilities.h>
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
    /// the particle's virtual mass m_v = c_v rho_f V [kg]; 0: none
    double virtual_mass = 0;
    /// its damping mass D [kg] (FlowStepHistory); 0: none
    double damping_mass = 0;
    /// the particle's angular acceleration as the last flow step saw it
    /// [1/s^2], and its virtual moment of inertia J_v = c_v J_f [kg m^2]
    /// (J_f that of the displaced fluid); 0: none
    AngularVector<dim> reference_angular_acceleration;
    double             virtual_inertia = 0;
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
   * the particle's mass. With a virtual mass m_v = c_v rho_f V, and the
   * damping mass D of a stiff response to the velocity (FlowStepHistory),
   * the particle moves as
   *   (m + m_v + D) a = F_c + m g + F_h + m_v a_ref,
   * a_ref the lagged acceleration: the lagged parts cancel (exactly for
   * m_v = m_a), steady states are unchanged (a = a_ref = 0), and the
   * amplification of the lag is (m_v - m_a) / (m + m_v) instead of
   * -m_a / m. Since the DEM integrates with the mass m, the external load
   * handed to it is
   *   F_ext = (m (F_h + m_v a_ref) - (m_v + D) (F_c + m g)) / (m + m_v + D),
   * F_c the contact forces of the same evaluation (the load source runs
   * after them) with what the load sources registered before this one
   * added (the lubrication of LubricationLoads). m_v = D = 0 gives F_ext = F_h.
   * The rotation is treated alike: a spinning particle drags the fluid inside
   * and around it along, and the lagged torque, held explicitly, makes a free
   * particle's spin grow without bound at density ratios near 1 (measured: a
   * neutrally buoyant disk in shear, x4 per two flow steps). With the virtual
   * moment of inertia J_v, (J + J_v) alpha = T_c + T_h + J_v alpha_ref, T_ext =
   * (J (T_h + J_v alpha_ref) - J_v T_c) / (J + J_v).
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
    /// @p gravity g of the DEM.
    HeldLoads(const MPI_Comm comm, const Tensor<1, dim> &gravity);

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
    Tensor<1, dim>                            gravity;
    std::unordered_map<BodyId, HeldLoad<dim>> held;
  };
} // namespace MeltDEM::Coupling

#endif
