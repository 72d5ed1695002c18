// DEMSolver: its particles written to and read from a checkpoint, and the
// resumption of a run from them (the lists rebuilt as at the last build).
#include <meltdem/core/exceptions.h>
#include <meltdem/core/mpi_utilities.h>
#include <meltdem/dem/dem_solver.h>
#include <meltdem/dem/particle_serialization.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace MeltDEM::DEM
{
  namespace
  {
    constexpr std::uint64_t particle_block_magic =
      0x4d656c7444454d51ULL; // "MeltDEMQ": the format with reference positions
  }                          // namespace



  template <int dim>
  void
  DEMSolver<dim>::write_particles(std::ostream &out) const
  {
    const ContactRecords<dim> r     = current_records();
    const auto               &x_ref = detection->reference_positions();
    std::vector<char>   head(sizeof(std::uint64_t) + 2 * sizeof(std::uint32_t) +
                           sizeof(std::uint64_t));
    const std::uint64_t magic = particle_block_magic, n = store.n_owned();
    const std::uint32_t d = dim, pad = 0;
    char               *h = head.data();
    std::memcpy(h, &magic, 8);
    std::memcpy(h + 8, &d, 4);
    std::memcpy(h + 12, &pad, 4);
    std::memcpy(h + 16, &n, 8);
    out.write(head.data(), head.size());
    std::vector<char> buffer;
    for (unsigned int i = 0; i < store.n_owned(); ++i)
      {
        buffer.clear();
        ParticleSerialization<dim>::pack(buffer,
                                         store,
                                         i,
                                         r,
                                         i < x_ref.size() ? x_ref[i] :
                                                            store.position[i]);
        out.write(buffer.data(), buffer.size());
      }
  }



  template <int dim>
  void
  DEMSolver<dim>::read_particles(const std::string &bytes)
  {
    const char *cursor = bytes.data(), *end = cursor + bytes.size();
    if (bytes.size() < 24)
      throw std::runtime_error("particle data cut short");
    std::uint64_t magic, n;
    std::uint32_t d;
    std::memcpy(&magic, cursor, 8);
    std::memcpy(&d, cursor + 8, 4);
    std::memcpy(&n, cursor + 16, 8);
    cursor += 24;
    if (magic != particle_block_magic || d != dim)
      throw std::runtime_error(
        "not a MeltDEM particle block of this format and dimension");
    if (n > bytes.size() / ParticleSerialization<dim>::fixed_bytes)
      throw std::runtime_error("it claims " + std::to_string(n) +
                               " particles, more than its data holds");
    if (store.n_owned() == 0 && !keep_records)
      {
        records.clear(0);
        restored_references.clear();
      }
    for (std::uint64_t k = 0; k < n; ++k)
      cursor = ParticleSerialization<dim>::unpack(cursor,
                                                  end,
                                                  properties.size(),
                                                  store,
                                                  records,
                                                  &restored_references);
    if (cursor != end)
      throw std::runtime_error("particle data longer than its count says");
    keep_records = true;
  }



  template <int dim>
  void
  DEMSolver<dim>::resume(const double                                time,
                         const unsigned long                         step,
                         const unsigned long                         builds,
                         const double                                last_build,
                         const std::array<std::vector<double>, dim> *cuts)
  {
    set_time(time, step);
    create_detection();
    wall_force.assign(wall_list.size(), Tensor<1, dim>());
    if (cuts && restored_references.size() == store.n_owned())
      {
        // the lists as the interrupted run built them: from the positions
        // and wall states of its last build, in the same particle order
        domain->set_cuts(*cuts);
        std::vector<Point<dim>> present(store.position.begin(),
                                        store.position.begin() +
                                          store.n_owned());
        std::copy(restored_references.begin(),
                  restored_references.end(),
                  store.position.begin());
        for (auto &wall : wall_list)
          wall->set_time(last_build);
        double r_max = 0;
        for (unsigned int i = 0; i < store.n_owned(); ++i)
          r_max = std::max(r_max, store.radius[i]);
        r_max = Utilities::MPI::max(r_max, comm);
        const double cutoff =
          2. * r_max + detection->skin() + detection->interaction_gap();
        detection->sort_order(store, cutoff, false);
        exchange.create_ghosts(store, *domain, cutoff);
        detection->build(store, wall_list, records);
        if (domain->n_ranks() > 1)
          for (double &reach : detection->wall_reaches())
            reach = Utilities::MPI::max(reach, comm);
        detection->set_n_builds(builds);
        build_time = last_build;
        std::copy(present.begin(), present.end(), store.position.begin());
        set_time(time, step);
        exchange.update_ghosts(store);
      }
    else
      {
        detection->set_n_builds(builds > 0 ? builds - 1 : 0);
        if (cuts)
          domain->set_cuts(*cuts);
        lost_particles += exchange.migrate(store, records, *domain);
        if (!cuts && domain->n_ranks() > 1)
          {
            domain->balance(store);
            lost_particles += exchange.migrate(store, records, *domain);
          }
        build_lists();
      }
    restored_references.clear();
    initialized = true;
  }



  template <int dim>
  void
  DEMSolver<dim>::write_external_loads(std::ostream &out) const
  {
    const std::size_t n =
      std::min<std::size_t>(external_loads.size(), store.n_owned());
    for (std::size_t i = 0; i < n; ++i)
      {
        out.write(reinterpret_cast<const char *>(&store.id[i]),
                  sizeof(ParticleId));
        for (int d = 0; d < dim; ++d)
          out.write(reinterpret_cast<const char *>(&external_loads[i].force[d]),
                    sizeof(double));
        for (int d = 0; d < axial_dim<dim>; ++d)
          out.write(reinterpret_cast<const char *>(
                      &external_loads[i].torque[d]),
                    sizeof(double));
      }
  }



  template <int dim>
  void
  DEMSolver<dim>::read_external_loads(const std::string &bytes)
  {
    constexpr std::size_t record =
      sizeof(ParticleId) + (dim + axial_dim<dim>)*sizeof(double);
    if (bytes.size() % record != 0)
      throw std::runtime_error("external loads of " +
                               std::to_string(bytes.size()) +
                               " bytes, not a whole number of records");
    external_loads.resize(store.n_owned());
    for (std::size_t k = 0; k < bytes.size(); k += record)
      {
        ParticleId id;
        std::memcpy(&id, bytes.data() + k, sizeof(ParticleId));
        const int i = store.find(id);
        if (i < 0 || static_cast<unsigned int>(i) >= store.n_owned())
          continue;
        const char *cursor = bytes.data() + k + sizeof(ParticleId);
        for (int d = 0; d < dim; ++d, cursor += sizeof(double))
          std::memcpy(&external_loads[i].force[d], cursor, sizeof(double));
        for (int d = 0; d < axial_dim<dim>; ++d, cursor += sizeof(double))
          std::memcpy(&external_loads[i].torque[d], cursor, sizeof(double));
        if (!std::isfinite(external_loads[i].force.norm()))
          throw std::runtime_error("a non-finite external load of particle " +
                                   std::to_string(id));
      }
  }



  template class DEMSolver<2>;
  template class DEMSolver<3>;
} // namespace MeltDEM::DEM
