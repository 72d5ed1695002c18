#ifndef meltdem_dem_time_step_h
#define meltdem_dem_time_step_h

#include <meltdem/dem/contact_properties.h>
#include <meltdem/dem/particle_store.h>
#include <meltdem/dem/wall.h>

#include <memory>
#include <string>
#include <vector>

#include <mpi.h>

namespace MeltDEM::DEM
{
  /**
   * Rayleigh time step of the smallest-rate particle [s]:
   * dt_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), minimised over the
   * particles (smallest radius with its own density and material); over the
   * owned particles of every rank of @p comm.
   */
  template <int dim>
  double
  rayleigh_time_step(const ParticleStore<dim> &particles,
                     const ContactProperties  &properties,
                     const MPI_Comm            comm);

  /**
   * Hertz contact duration t_c = 2.868 (m_e^2 / (R_e Y_e^2 v))^{1/5} [s] at
   * impact speed @p speed, minimised over the contacts that can occur: the
   * smallest particle of each material with the smallest of every other (and
   * itself), and with each wall; the smallest particles are those of every
   * rank of @p comm. Infinite for speed 0.
   */
  template <int dim>
  double
  hertz_contact_time(const ParticleStore<dim>                      &particles,
                     const ContactProperties                       &properties,
                     const std::vector<std::unique_ptr<Wall<dim>>> &walls,
                     const double                                   speed,
                     const MPI_Comm                                 comm);

  /// Analytic elastic Hertz impact (contact_model.md).
  struct HertzImpact
  {
    double max_overlap; ///< (15 m_e v^2 / (16 Y_e sqrt(R_e)))^{2/5} [m]
    double max_force;   ///< 4/3 Y_e sqrt(R_e) delta_max^{3/2} [N]
    double duration;    ///< 2.94326 delta_max / v [s]
  };

  HertzImpact
  hertz_impact(const double effective_mass,
               const double effective_radius,
               const double effective_modulus,
               const double speed);

  /// Time stepping parameters, subsection "Time".
  struct TimeStepData
  {
    double start_time = 0;
    double end_time   = 1e-3;
    /// Given time step [s]; 0: automatic.
    double time_step = 0;
    /// Automatic choice: dt <= rayleigh_fraction dt_R ...
    double rayleigh_fraction = 0.15;
    /// ... and dt <= t_c / steps_per_contact at the expected maximum speed.
    double steps_per_contact = 100;
    /// Largest impact speed expected [m/s]; 0: estimated from the initial
    /// velocities, the wall speeds and a free fall across the domain.
    double expected_speed = 0;
    /// Accept a time step above the stable limit.
    bool force_time_step = false;

    void
    add_parameters(ParameterHandler &prm);

    void
    check(const std::string &section) const;
  };

  /// The time step with what limits it, as chosen by choose_time_step().
  struct TimeStepChoice
  {
    double time_step;
    double rayleigh_time_step;
    double contact_time; ///< t_c at expected_speed (inf if 0)
    double expected_speed;
    /// dt_stable = min(dt_R, t_c / 3): above it the explicit contact
    /// integration is unstable or meaningless.
    double stable_limit;
    std::string
    report() const;
  };

  /**
   * Choose (or check) the time step: automatic dt = min(f_R dt_R, t_c / N_c);
   * a given dt above the stable limit is refused with InputError unless
   * forced. Every rank of @p comm gets the same choice, made from the
   * particles of all of them.
   */
  template <int dim>
  TimeStepChoice
  choose_time_step(const TimeStepData                            &data,
                   const ParticleStore<dim>                      &particles,
                   const ContactProperties                       &properties,
                   const std::vector<std::unique_ptr<Wall<dim>>> &walls,
                   const double   expected_speed,
                   const MPI_Comm comm);
} // namespace MeltDEM::DEM

#endif
