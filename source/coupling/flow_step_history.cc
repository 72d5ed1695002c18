#include <meltdem/coupling/flow_step_history.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace MeltDEM::Coupling
{
  namespace
  {
    /// doubles per record after the id: two velocities, two angular
    /// velocities, the force, the damping mass and the force flag
    template <int dim>
    constexpr std::size_t record_doubles = 3 * dim + 2 * axial_dim<dim> + 2;

    template <int dim>
    constexpr std::size_t record_bytes = sizeof(BodyId) + record_doubles<dim> *
                                                            sizeof(double);
  } // namespace



  template <int dim>
  const typename FlowStepHistory<dim>::Entry *
  FlowStepHistory<dim>::find(const BodyId id) const
  {
    const auto it = entries.find(id);
    return it == entries.end() ? nullptr : &it->second;
  }



  template <int dim>
  double
  FlowStepHistory<dim>::damping_mass(const BodyId          id,
                                     const double          mass,
                                     const double          virtual_mass,
                                     const Tensor<1, dim> &v,
                                     const Tensor<1, dim> &force,
                                     const Tensor<1, dim> &gravity,
                                     const double          dt,
                                     const double largest_response) const
  {
    const Entry *past = find(id);
    if (!past)
      return 0;
    const double kept = std::min(past->damping_mass, largest_response);
    // Without a measurable change (a steady particle) D is kept: letting it
    // lapse there would let the explicit instability regrow to the noise
    // level and be caught again, a limit cycle of small bursts.
    const Tensor<1, dim> dv = v - past->velocity[0];
    const double         scale =
      std::max({v.norm(), past->velocity[0].norm(), gravity.norm() * dt});
    if (!past->has_force || !(dv.norm() > velocity_noise * scale))
      return kept;
    // force swings below a fraction of the particle's load scale are the
    // mask's sampling noise as it crosses the cells: the particle's own
    // answer to that noise, dv = dt dF / (m + m_v + D), would measure a
    // response of the order of its effective mass, D included, and raise D
    // without bound (measured: a sphere at terminal velocity in open fluid,
    // force noise 0.8% of its weight, D grew to 1,750 rho_f V)
    const double load_scale =
      std::max({mass * gravity.norm(), force.norm(), past->force.norm()});
    if (!((force - past->force).norm() > force_noise * load_scale))
      return damping_mass_decay * kept;
    // above the penalty's bound the force change is not the particle's own
    // answer (measured in a heap of 150 disks settling in liquid: responses
    // of 9e4 rho_f V against a bound of 4096, the neighbours' contacts
    // and motion changing both dF and dv)
    return std::max(response_damping_mass(mass,
                                          virtual_mass,
                                          force - past->force,
                                          dv,
                                          dt,
                                          largest_response),
                    damping_mass_decay * kept);
  }



  template <int dim>
  double
  FlowStepHistory<dim>::response_damping_mass(const double mass,
                                              const double virtual_mass,
                                              const Tensor<1, dim> &dF,
                                              const Tensor<1, dim> &dv,
                                              const double          dt,
                                              const double largest_response)
  {
    const double response = -dt * (dF * dv) / (dv * dv);
    return std::isfinite(response) && response > mass + 2 * virtual_mass &&
               response <= largest_response ?
             response :
             0.;
  }



  template <int dim>
  void
  FlowStepHistory<dim>::advance(
    const std::vector<BodyId>             &ids,
    const std::vector<Tensor<1, dim>>     &velocities,
    const std::vector<AngularVector<dim>> &angular_velocities,
    const std::vector<Tensor<1, dim>>     &forces,
    const std::vector<double>             &damping_masses)
  {
    std::unordered_map<BodyId, Entry> next;
    next.reserve(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i)
      {
        const Entry *past     = find(ids[i]);
        Entry       &e        = next[ids[i]];
        e.velocity[0]         = velocities[i];
        e.velocity[1]         = past ? past->velocity[0] : velocities[i];
        e.angular_velocity[0] = angular_velocities[i];
        e.angular_velocity[1] =
          past ? past->angular_velocity[0] : angular_velocities[i];
        e.force        = forces[i];
        e.has_force    = true;
        e.damping_mass = damping_masses[i];
      }
    entries.swap(next);
  }



  template <int dim>
  void
  FlowStepHistory<dim>::write_entry(std::ostream &out,
                                    const BodyId  id,
                                    const Entry  &e)
  {
    out.write(reinterpret_cast<const char *>(&id), sizeof(BodyId));
    std::array<double, record_doubles<dim>> values;
    std::size_t                             k = 0;
    for (const auto &v : e.velocity)
      for (int d = 0; d < dim; ++d)
        values[k++] = v[d];
    for (const auto &w : e.angular_velocity)
      for (int d = 0; d < axial_dim<dim>; ++d)
        values[k++] = w[d];
    for (int d = 0; d < dim; ++d)
      values[k++] = e.force[d];
    values[k++] = e.damping_mass;
    values[k++] = e.has_force ? 1. : 0.;
    out.write(reinterpret_cast<const char *>(values.data()),
              sizeof(double) * values.size());
  }



  template <int dim>
  void
  FlowStepHistory<dim>::write(std::ostream &out) const
  {
    for (const auto &[id, e] : entries)
      write_entry(out, id, e);
  }



  template <int dim>
  void
  FlowStepHistory<dim>::hand_over(
    const MPI_Comm                           comm,
    const std::function<bool(const BodyId)> &owned)
  {
    if (Utilities::MPI::n_mpi_processes(comm) == 1)
      return;
    std::ostringstream departed;
    for (auto it = entries.begin(); it != entries.end();)
      if (!owned(it->first))
        {
          write_entry(departed, it->first, it->second);
          it = entries.erase(it);
        }
      else
        ++it;
    const std::string       bytes = departed.str();
    const std::vector<char> mine(bytes.begin(), bytes.end());
    for (const auto &from : Utilities::MPI::all_gather(comm, mine))
      {
        FlowStepHistory<dim> arrived;
        arrived.read(std::string(from.begin(), from.end()));
        for (const auto &[id, e] : arrived.entries)
          if (owned(id))
            entries[id] = e;
      }
  }



  template <int dim>
  void
  FlowStepHistory<dim>::read(const std::string &bytes)
  {
    if (bytes.size() % record_bytes<dim> != 0)
      throw std::runtime_error(std::to_string(bytes.size()) +
                               " bytes, not a whole number of records");
    for (std::size_t k = 0; k < bytes.size(); k += record_bytes<dim>)
      {
        BodyId id;
        std::memcpy(&id, bytes.data() + k, sizeof(BodyId));
        std::array<double, record_doubles<dim>> values;
        std::memcpy(values.data(),
                    bytes.data() + k + sizeof(BodyId),
                    sizeof(double) * values.size());
        Entry      &e = entries[id];
        std::size_t j = 0;
        for (auto &v : e.velocity)
          for (int d = 0; d < dim; ++d)
            v[d] = values[j++];
        for (auto &w : e.angular_velocity)
          for (int d = 0; d < axial_dim<dim>; ++d)
            w[d] = values[j++];
        for (int d = 0; d < dim; ++d)
          e.force[d] = values[j++];
        e.damping_mass = values[j++];
        e.has_force    = values[j++] != 0;
        if (!std::isfinite(e.damping_mass) || e.damping_mass < 0)
          throw std::runtime_error("a damping mass of " +
                                   std::to_string(e.damping_mass) +
                                   " kg for particle " + std::to_string(id));
      }
  }



  template class FlowStepHistory<2>;
  template class FlowStepHistory<3>;
} // namespace MeltDEM::Coupling
