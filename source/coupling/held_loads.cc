#include <meltdem/coupling/held_loads.h>
#include <meltdem/dem/particle_store.h>

#include <deal.II/base/numbers.h>

#include <cstring>

namespace MeltDEM::Coupling
{
  template <int dim>
  HeldLoads<dim>::HeldLoads(const MPI_Comm comm, const Tensor<1, dim> &gravity)
    : comm(comm)
    , gravity(gravity)
  {
  }



  template <int dim>
  void
  HeldLoads<dim>::set(const std::vector<BodyId>        &ids,
                      const std::vector<HeldLoad<dim>> &loads)
  {
    AssertDimension(ids.size(), loads.size());
    held.clear();
    held.reserve(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i)
      held.emplace(ids[i], loads[i]);
  }



  template <int dim>
  void
  HeldLoads<dim>::add_loads(const DEM::ParticleStore<dim> &particles,
                            const double,
                            std::vector<RigidBodyLoad<dim>> &loads)
  {
    const unsigned int n = particles.n_owned();
    if (Utilities::MPI::n_mpi_processes(comm) > 1)
      {
        // the loads of particles that left this rank, as raw records: the
        // id's bytes, force, torque, reference acceleration
        constexpr unsigned int per = 4 + 2 * dim + 2 * axial_dim<dim>;
        // the store's id table answers which particles are owned here
        const auto owned = [&](const BodyId id) {
          return particles.find(id) >= 0;
        };
        std::vector<double> left;
        for (auto it = held.begin(); it != held.end();)
          if (!owned(it->first))
            {
              double id_bits;
              std::memcpy(&id_bits, &it->first, sizeof(double));
              left.push_back(id_bits);
              for (int d = 0; d < dim; ++d)
                left.push_back(it->second.load.force[d]);
              for (int d = 0; d < axial_dim<dim>; ++d)
                left.push_back(it->second.load.torque[d]);
              for (int d = 0; d < dim; ++d)
                left.push_back(it->second.reference_acceleration[d]);
              left.push_back(it->second.virtual_mass);
              left.push_back(it->second.damping_mass);
              for (int d = 0; d < axial_dim<dim>; ++d)
                left.push_back(it->second.reference_angular_acceleration[d]);
              left.push_back(it->second.virtual_inertia);
              it = held.erase(it);
            }
          else
            ++it;
        for (const auto &from : Utilities::MPI::all_gather(comm, left))
          for (std::size_t k = 0; k + per <= from.size(); k += per)
            {
              BodyId id;
              std::memcpy(&id, &from[k], sizeof(double));
              if (!owned(id))
                continue;
              HeldLoad<dim> h;
              unsigned int  j = k + 1;
              for (int d = 0; d < dim; ++d)
                h.load.force[d] = from[j++];
              for (int d = 0; d < axial_dim<dim>; ++d)
                h.load.torque[d] = from[j++];
              for (int d = 0; d < dim; ++d)
                h.reference_acceleration[d] = from[j++];
              h.virtual_mass = from[j++];
              h.damping_mass = from[j++];
              for (int d = 0; d < axial_dim<dim>; ++d)
                h.reference_angular_acceleration[d] = from[j++];
              h.virtual_inertia = from[j++];
              held[id]          = h;
            }
      }
    for (unsigned int i = 0; i < n; ++i)
      {
        const auto it = held.find(particles.id[i]);
        if (it == held.end())
          continue;
        // the contact loads of this evaluation: the store's and what the
        // sources before this one added (lubrication)
        const Tensor<1, dim>     F_c = particles.force[i] + loads[i].force;
        const AngularVector<dim> T_c = particles.torque[i] + loads[i].torque;
        const HeldLoad<dim>     &h   = it->second;
        const double             J_v = h.virtual_inertia;
        if (J_v == 0)
          loads[i].torque += h.load.torque;
        else
          {
            const double J = 1. / particles.inverse_inertia[i];
            loads[i].torque +=
              (J * (h.load.torque + J_v * h.reference_angular_acceleration) -
               J_v * T_c) /
              (J + J_v);
          }
        const double m_v = h.virtual_mass, D = h.damping_mass;
        if (m_v == 0 && D == 0)
          {
            loads[i].force += h.load.force;
            continue;
          }
        const double m = 1. / particles.inverse_mass[i];
        loads[i].force += (m * (h.load.force + m_v * h.reference_acceleration) -
                           (m_v + D) * (F_c + m * gravity)) /
                          (m + m_v + D);
      }
  }



  template class HeldLoads<2>;
  template class HeldLoads<3>;
} // namespace MeltDEM::Coupling
