#include <meltdem/core/exceptions.h>
#include <meltdem/dem/time_step.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace MeltDEM::DEM
{
  template <int dim>
  double
  rayleigh_time_step(const ParticleStore<dim> &particles,
                     const ContactProperties  &properties,
                     const MPI_Comm            comm)
  {
    double dt = std::numeric_limits<double>::infinity();
    for (unsigned int i = 0; i < particles.n_owned(); ++i)
      {
        const MaterialData &m  = properties.material(particles.material[i]);
        const double        nu = m.poisson_ratio;
        dt                     = std::min(dt,
                      M_PI * particles.radius[i] *
                        std::sqrt(particles.density(i) / m.shear_modulus()) /
                        (0.1631 * nu + 0.8766));
      }
    return Utilities::MPI::min(dt, comm);
  }



  namespace
  {
    double
    contact_time(const double m_e,
                 const double r_e,
                 const double y_e,
                 const double v)
    {
      return 2.868 * std::pow(m_e * m_e / (r_e * y_e * y_e * v), 0.2);
    }
  } // namespace



  template <int dim>
  double
  hertz_contact_time(const ParticleStore<dim>                      &particles,
                     const ContactProperties                       &properties,
                     const std::vector<std::unique_ptr<Wall<dim>>> &walls,
                     const double                                   speed,
                     const MPI_Comm                                 comm)
  {
    if (!(speed > 0))
      return std::numeric_limits<double>::infinity();
    // smallest particle of each material on any rank: (radius, inverse
    // mass), the lighter one of equal radii (the shorter contact)
    std::map<unsigned int, std::pair<double, double>> smallest;
    const auto consider = [&](const unsigned int material,
                              const double       radius,
                              const double       inverse_mass) {
      const auto it = smallest.find(material);
      if (it == smallest.end() || radius < it->second.first ||
          (radius == it->second.first && inverse_mass > it->second.second))
        smallest[material] = {radius, inverse_mass};
    };
    for (unsigned int i = 0; i < particles.n_owned(); ++i)
      consider(particles.material[i],
               particles.radius[i],
               particles.inverse_mass[i]);
    std::vector<double> local;
    for (const auto &[m, s] : smallest)
      local.insert(local.end(), {double(m), s.first, s.second});
    for (const auto &from_rank : Utilities::MPI::all_gather(comm, local))
      for (std::size_t k = 0; k + 2 < from_rank.size(); k += 3)
        consider(static_cast<unsigned int>(from_rank[k]),
                 from_rank[k + 1],
                 from_rank[k + 2]);

    double t = std::numeric_limits<double>::infinity();
    for (const auto &[ma, a] : smallest)
      {
        for (const auto &[mb, b] : smallest)
          {
            const double r_e = a.first * b.first / (a.first + b.first);
            const double m_e = 1. / (a.second + b.second);
            t                = std::min(
              t,
              contact_time(m_e, r_e, properties(ma, mb).youngs_modulus, speed));
          }
        for (const auto &wall : walls)
          t = std::min(
            t,
            contact_time(1. / a.second,
                         a.first,
                         properties(ma, wall->material()).youngs_modulus,
                         speed));
      }
    return t;
  }



  HertzImpact
  hertz_impact(const double m_e,
               const double r_e,
               const double y_e,
               const double v)
  {
    HertzImpact h;
    h.max_overlap =
      std::pow(15. * m_e * v * v / (16. * y_e * std::sqrt(r_e)), 0.4);
    h.max_force = 4. / 3. * y_e * std::sqrt(r_e) * std::pow(h.max_overlap, 1.5);
    // t_c = 2 delta_max / v * int_0^1 (1 - x^{5/2})^{-1/2} dx
    //     = (4/5) sqrt(pi) Gamma(2/5) / Gamma(9/10) delta_max / v = 2.94326
    //     delta_max / v
    h.duration = 0.8 * std::sqrt(M_PI) * std::tgamma(0.4) / std::tgamma(0.9) *
                 h.max_overlap / v;
    return h;
  }



  void
  TimeStepData::add_parameters(ParameterHandler &prm)
  {
    prm.add_parameter("start time", start_time, "Simulated start time [s].");
    prm.add_parameter("end time", end_time, "Simulated end time [s].");
    prm.add_parameter("time step",
                      time_step,
                      "DEM time step [s]; 0 chooses min(Rayleigh fraction * "
                      "dt_R, t_c / steps per contact).");
    prm.add_parameter("Rayleigh fraction",
                      rayleigh_fraction,
                      "Automatic time step: fraction of the Rayleigh time "
                      "step dt_R of the smallest particle, in (0, 1].");
    prm.add_parameter(
      "steps per contact",
      steps_per_contact,
      "Automatic time step: steps per Hertz contact duration "
      "t_c at the expected maximum speed, >= 3. The restitution "
      "error is about 0.4% at 100 steps and 1.5% at 50 (it "
      "converges at order 5/4, see benchmarks/README.md).");
    prm.add_parameter("expected maximum speed",
                      expected_speed,
                      "Largest impact speed [m/s] expected; 0 estimates it as "
                      "max(2 v_p, v_p + v_w) + sqrt(2 g H): v_p the fastest "
                      "particle, v_w the fastest wall, H the domain height "
                      "along gravity.");
    prm.add_parameter("force time step",
                      force_time_step,
                      "Run with a given time step even above the stable "
                      "limit min(dt_R, t_c/3).");
  }



  void
  TimeStepData::check(const std::string &section) const
  {
    check_input(std::isfinite(end_time) && end_time > start_time,
                "parameter '" + section + "/end time'",
                "end time " + to_string(end_time) +
                  " is not after start time " + to_string(start_time),
                "end time > start time");
    check_input(time_step >= 0 && std::isfinite(time_step),
                "parameter '" + section + "/time step'",
                "dt = " + to_string(time_step),
                "0 (automatic) or a finite value > 0 [s]");
    check_input(rayleigh_fraction > 0 && rayleigh_fraction <= 1,
                "parameter '" + section + "/Rayleigh fraction'",
                to_string(rayleigh_fraction),
                "0 < fraction <= 1");
    check_input(steps_per_contact >= 3,
                "parameter '" + section + "/steps per contact'",
                to_string(steps_per_contact),
                "a value >= 3");
    check_input(expected_speed >= 0 && std::isfinite(expected_speed),
                "parameter '" + section + "/expected maximum speed'",
                to_string(expected_speed),
                "0 (automatic) or a finite speed > 0 [m/s]");
  }



  std::string
  TimeStepChoice::report() const
  {
    std::ostringstream s;
    s << "time step dt = " << time_step
      << " s: dt/dt_R = " << time_step / rayleigh_time_step
      << " (dt_R = " << rayleigh_time_step << " s)";
    if (std::isfinite(contact_time))
      s << ", t_c/dt = " << contact_time / time_step
        << " (t_c = " << contact_time << " s at " << expected_speed << " m/s)";
    else
      s << ", no impact speed expected";
    s << ", stable limit " << stable_limit << " s";
    return s.str();
  }



  template <int dim>
  TimeStepChoice
  choose_time_step(const TimeStepData                            &data,
                   const ParticleStore<dim>                      &particles,
                   const ContactProperties                       &properties,
                   const std::vector<std::unique_ptr<Wall<dim>>> &walls,
                   const double   expected_speed,
                   const MPI_Comm comm)
  {
    TimeStepChoice c;
    c.expected_speed     = expected_speed;
    c.rayleigh_time_step = rayleigh_time_step(particles, properties, comm);
    c.contact_time =
      hertz_contact_time(particles, properties, walls, expected_speed, comm);
    c.stable_limit = std::min(c.rayleigh_time_step, c.contact_time / 3.);
    if (data.time_step > 0)
      {
        c.time_step = data.time_step;
        check_input(
          c.time_step <= c.stable_limit || data.force_time_step ||
            !std::isfinite(c.stable_limit),
          "parameter 'Time/time step'",
          "dt = " + to_string(c.time_step) + " s is above the stable limit " +
            to_string(c.stable_limit) +
            " s = min(dt_R, t_c/3), with the Rayleigh time step dt_R = " +
            to_string(c.rayleigh_time_step) + " s of the smallest particle" +
            (std::isfinite(c.contact_time) ?
               " and the Hertz contact time t_c = " +
                 to_string(c.contact_time) + " s at the expected speed " +
                 to_string(expected_speed) + " m/s" :
               std::string()),
          "dt <= " + to_string(c.stable_limit) +
            " s, 0 for the automatic choice, or set 'Time/force time step = true'");
      }
    else
      {
        c.time_step = std::min(data.rayleigh_fraction * c.rayleigh_time_step,
                               c.contact_time / data.steps_per_contact);
        check_input(std::isfinite(c.time_step),
                    "parameter 'Time/time step'",
                    "the automatic time step needs at least one particle",
                    "a given time step > 0, or particles in the scene");
      }
    return c;
  }



  template double
  rayleigh_time_step<2>(const ParticleStore<2> &,
                        const ContactProperties &,
                        const MPI_Comm);
  template double
  rayleigh_time_step<3>(const ParticleStore<3> &,
                        const ContactProperties &,
                        const MPI_Comm);
  template double
  hertz_contact_time<2>(const ParticleStore<2> &,
                        const ContactProperties &,
                        const std::vector<std::unique_ptr<Wall<2>>> &,
                        const double,
                        const MPI_Comm);
  template double
  hertz_contact_time<3>(const ParticleStore<3> &,
                        const ContactProperties &,
                        const std::vector<std::unique_ptr<Wall<3>>> &,
                        const double,
                        const MPI_Comm);
  template TimeStepChoice
  choose_time_step<2>(const TimeStepData &,
                      const ParticleStore<2> &,
                      const ContactProperties &,
                      const std::vector<std::unique_ptr<Wall<2>>> &,
                      const double,
                      const MPI_Comm);
  template TimeStepChoice
  choose_time_step<3>(const TimeStepData &,
                      const ParticleStore<3> &,
                      const ContactProperties &,
                      const std::vector<std::unique_ptr<Wall<3>>> &,
                      const double,
                      const MPI_Comm);
} // namespace MeltDEM::DEM
