#ifndef meltdem_coupling_flow_step_history_h
#define meltdem_coupling_flow_step_history_h

#include <meltdem/core/rigid_body.h>
#include <meltdem/core/tensor_utilities.h>

#include <deal.II/base/tensor.h>

#include <array>
#include <functional>
#include <ostream>
#include <string>
#include <unordered_map>
#include <vector>

#include <mpi.h>

namespace MeltDEM::Coupling
{
  using namespace dealii;

  /**
   * What the coupling keeps of each particle from one flow step to the next,
   * keyed by particle id on the rank that owned it: its velocities and
   * angular velocities at the last two flow steps (for the accelerations
   * the flow step saw), the
   * hydrodynamic force of the last step and its damping mass.
   *
   * The flow's load answers the particle's velocity one step late,
   * F_h^{n+1} = F_0 - K v^n. Held explicitly over the next step, this
   * multiplies a disturbance by 1 - K dt / m: unstable once K dt > 2 m,
   * which the virtual mass (HeldLoads) only shifts to K dt > 2 m + 4 m_v.
   * Near a wall or another particle that the mesh does not resolve, the
   * fluid trapped in the gap makes K dt hundreds of times rho_f V. The
   * response is therefore measured from the last two steps,
   *   K dt = -dt (dF . dv) / |dv|^2,  dF = F^{n+1} - F^n, dv = v^n - v^{n-1},
   * and where it exceeds what the explicit exchange bears (m + 2 m_v), the
   * particle is given the damping mass D = K dt: it moves with
   *   (m + m_v + D) (v^{n+1} - v^n) / dt = F_c + m g + F_h + m_v a_ref,
   * the linearly implicit (backward Euler) treatment of that response, so
   * that a disturbance decays by m / (m + K dt) per step instead of
   * growing. No response to the particle's own velocity can exceed what the
   * penalty gives a particle whose surrounding fluid does not move at all,
   * rho_f V dt / eta (eta the penalty time): a larger measured one is
   * another particle's or a contact's doing (a dense suspension) and
   * measures nothing, and D never exceeds that bound. Steady states and
   * steady motion do not depend on D. Where the
   * measured response softens (the gap opens) or the force changes by less
   * than force_noise of the particle's load scale D decays by the factor
   * damping_mass_decay per flow step; while the particle's velocity does
   * not change measurably it is kept.
   */
  template <int dim>
  class FlowStepHistory
  {
  public:
    /// Per flow step a damping mass keeps this fraction of its value when
    /// a smaller response is measured (half-life about 7 flow steps).
    static constexpr double damping_mass_decay = 0.9;

    /// A velocity change below this fraction of the particle's velocity
    /// scale (|v|, |g| dt) is solver noise: no response is measured from it.
    static constexpr double velocity_noise = 1e-6;

    /// A change of the hydrodynamic force below this fraction of the
    /// particle's load scale (its weight m |g|, |F|) measures no response:
    /// the mask's sampling noise as a particle crosses the cells is about 1%
    /// of the weight; an unstable exchange swings by many weights.
    static constexpr double force_noise = 0.1;

    struct Entry
    {
      /// velocities at the last and the one before [m/s]
      std::array<Tensor<1, dim>, 2> velocity;
      /// angular velocities at the last and the one before [1/s]
      std::array<AngularVector<dim>, 2> angular_velocity;
      /// hydrodynamic force of the last flow step [N]; valid if has_force
      Tensor<1, dim> force;
      bool           has_force = false;
      /// damping mass of the last flow step [kg]
      double damping_mass = 0;
    };

    /// The entry of @p id, or nullptr (a particle new here).
    const Entry *
    find(const BodyId id) const;

    /**
     * The damping mass D [kg] for particle @p id of mass @p mass [kg] and
     * virtual mass @p virtual_mass [kg], from its velocity @p v at the flow
     * step just taken, the force @p force [N] that step gave, the step @p dt
     * [s] and gravity @p gravity (its velocity scale). @p largest_response
     * [kg] bounds the response the flow can give: rho_f V dt / eta for the
     * penalty time eta of the step (infinite: no bound).
     */
    double
    damping_mass(const BodyId          id,
                 const double          mass,
                 const double          virtual_mass,
                 const Tensor<1, dim> &v,
                 const Tensor<1, dim> &force,
                 const Tensor<1, dim> &gravity,
                 const double          dt,
                 const double          largest_response) const;

    /**
     * The damping mass [kg] of a measured response: the force change
     * @p dF [N] that followed the velocity change @p dv [m/s] over a step
     * @p dt [s] gives K dt = -dt (dF . dv) / |dv|^2; it is returned where it
     * exceeds what the explicit exchange bears, m + 2 m_v (@p mass,
     * @p virtual_mass [kg]), and lies within @p largest_response [kg], and 0
     * otherwise.
     */
    static double
    response_damping_mass(const double          mass,
                          const double          virtual_mass,
                          const Tensor<1, dim> &dF,
                          const Tensor<1, dim> &dv,
                          const double          dt,
                          const double          largest_response);

    /// Replace the history by that of the flow step just taken: for each of
    /// @p ids its velocity, angular velocity, force and damping mass there.
    void
    advance(const std::vector<BodyId>             &ids,
            const std::vector<Tensor<1, dim>>     &velocities,
            const std::vector<AngularVector<dim>> &angular_velocities,
            const std::vector<Tensor<1, dim>>     &forces,
            const std::vector<double>             &damping_masses);

    /**
     * Hand the entries of particles that migrated during the DEM sub-steps
     * to their new owners (collective over @p comm; one gather of the
     * departed entries only): entries of ids for which @p owned is false
     * leave this rank, and those that arrive for ids @p owned here are
     * taken. Without it a migrated particle's next flow step had no history
     * (its reference acceleration formed from fewer levels, its damping
     * mass restarted), and 1 and 2 ranks parted.
     */
    void
    hand_over(const MPI_Comm                           comm,
              const std::function<bool(const BodyId)> &owned);

    /// Binary records for a checkpoint.
    void
    write(std::ostream &out) const;

    /// Add the records of @p bytes (write()); throws std::runtime_error for
    /// damaged data.
    void
    read(const std::string &bytes);

  private:
    std::unordered_map<BodyId, Entry> entries;

    /// The binary record of one entry (write(), read()).
    static void
    write_entry(std::ostream &out, const BodyId id, const Entry &e);
  };
} // namespace MeltDEM::Coupling

#endif
