#include <meltdem/dem/particle_exchange.h>
#include <meltdem/dem/particle_serialization.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

namespace MeltDEM::DEM
{
  namespace
  {
    template <typename T>
    void
    put(std::vector<char> &buffer, const T &value)
    {
      const std::size_t at = buffer.size();
      buffer.resize(at + sizeof(T));
      std::memcpy(buffer.data() + at, &value, sizeof(T));
    }

    template <typename T>
    T
    get(const char *&cursor)
    {
      T value;
      std::memcpy(&value, cursor, sizeof(T));
      cursor += sizeof(T);
      return value;
    }

    /// The state a ghost needs.
    template <int dim>
    struct GhostState
    {
      Point<dim>         position;
      Tensor<1, dim>     velocity, predicted_velocity;
      AngularVector<dim> angular_velocity, predicted_angular_velocity;
    };

    template <int dim>
    GhostState<dim>
    ghost_state(const ParticleStore<dim> &p,
                const unsigned int        i,
                const Tensor<1, dim>     &shift)
    {
      return {p.position[i] + shift,
              p.velocity[i],
              p.predicted_velocity[i],
              p.angular_velocity[i],
              p.predicted_angular_velocity[i]};
    }

    template <int dim>
    void
    set_ghost_state(ParticleStore<dim>    &p,
                    const unsigned int     g,
                    const GhostState<dim> &s)
    {
      p.position[g]                   = s.position;
      p.velocity[g]                   = s.velocity;
      p.predicted_velocity[g]         = s.predicted_velocity;
      p.angular_velocity[g]           = s.angular_velocity;
      p.predicted_angular_velocity[g] = s.predicted_angular_velocity;
    }
  } // namespace



  template <int dim>
  unsigned long
  ParticleExchange<dim>::migrate(ParticleStore<dim>             &p,
                                 ContactRecords<dim>            &records,
                                 const DomainDecomposition<dim> &domain)
  {
    if (p.size() != p.n_owned())
      throw std::logic_error("ParticleExchange::migrate() with ghosts present");
    const unsigned int size = domain.n_ranks(), rank = domain.rank();
    std::vector<std::vector<char>> send(size);
    std::vector<unsigned int>      keep;
    unsigned long                  lost = 0;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      {
        p.position[i] = domain.wrap(p.position[i]);
        if (domain.is_outside(p.position[i]))
          {
            ++lost;
            continue;
          }
        const unsigned int owner = domain.owner(p.position[i]);
        if (owner == rank)
          {
            keep.push_back(i);
            continue;
          }
        ParticleSerialization<dim>::pack(send[owner],
                                         p,
                                         i,
                                         records,
                                         p.position[i]);
      }
    if (keep.size() != p.n_owned())
      {
        p.permute(keep);
        records.permute(keep);
      }
    if (size > 1)
      {
        const auto received = exchange_buffers(domain.communicator(), send);
        for (unsigned int source = 0; source < size; ++source)
          {
            const char *cursor = received[source].data();
            const char *end    = cursor + received[source].size();
            while (cursor < end)
              cursor = ParticleSerialization<dim>::unpack(
                cursor,
                end,
                std::numeric_limits<unsigned int>::max(),
                p,
                records,
                nullptr);
          }
        lost = Utilities::MPI::sum(lost, domain.communicator());
      }
    return lost;
  }



  template <int dim>
  void
  ParticleExchange<dim>::create_ghosts(ParticleStore<dim>             &p,
                                       const DomainDecomposition<dim> &domain,
                                       const double                    cutoff)
  {
    comm                    = domain.communicator();
    my_rank                 = domain.rank();
    const unsigned int size = domain.n_ranks();
    send_lists.assign(size, {});
    receive_start.assign(size, 0);
    receive_count.assign(size, 0);
    ghosts = 0;

    bool any_periodic = false;
    for (int d = 0; d < dim; ++d)
      any_periodic = any_periodic || domain.geometry().periodic[d];
    if (size == 1 && !any_periodic)
      return;

    const unsigned int n = p.n_owned();
    for (unsigned int i = 0; i < n; ++i)
      domain.for_each_box_near(p.position[i],
                               cutoff,
                               [&](const unsigned int    r,
                                   const Tensor<1, dim> &shift) {
                                 send_lists[r].push_back({i, shift});
                               });

    std::vector<std::vector<char>> send(size);
    for (unsigned int r = 0; r < size; ++r)
      if (r != my_rank)
        for (const auto &e : send_lists[r])
          {
            std::vector<char> &b = send[r];
            put(b, p.id[e.index]);
            put(b, p.radius[e.index]);
            put(b, p.inverse_mass[e.index]);
            put(b, p.inverse_inertia[e.index]);
            put(b, p.material[e.index]);
            put(b, ghost_state(p, e.index, e.shift));
          }
    const auto received = exchange_buffers(comm, send);
    for (unsigned int source = 0; source < size; ++source)
      {
        receive_start[source] = p.size();
        if (source == my_rank)
          {
            for (const auto &e : send_lists[source])
              p.add_ghost_copy(e.index, e.shift);
          }
        else
          {
            const char *cursor = received[source].data();
            const char *end    = cursor + received[source].size();
            while (cursor < end)
              {
                const auto         id     = get<ParticleId>(cursor);
                const auto         radius = get<double>(cursor);
                const auto         im     = get<double>(cursor);
                const auto         ii     = get<double>(cursor);
                const auto         mat    = get<std::uint32_t>(cursor);
                const unsigned int g =
                  p.add_ghost_state(id, radius, im, ii, mat);
                set_ghost_state(p, g, get<GhostState<dim>>(cursor));
              }
          }
        receive_count[source] = p.size() - receive_start[source];
      }
    ghosts = p.size() - n;
  }



  template <int dim>
  void
  ParticleExchange<dim>::update_ghosts(ParticleStore<dim> &p) const
  {
    const unsigned int size = send_lists.size();
    if (ghosts == 0 && size <= 1)
      return;
    // periodic images of own particles
    if (my_rank < size)
      {
        unsigned int g = receive_start[my_rank];
        for (const auto &e : send_lists[my_rank])
          set_ghost_state(p, g++, ghost_state(p, e.index, e.shift));
      }
    if (size <= 1)
      return;
    std::vector<std::vector<char>> send(size);
    for (unsigned int r = 0; r < size; ++r)
      if (r != my_rank)
        {
          send[r].resize(send_lists[r].size() * sizeof(GhostState<dim>));
          char *cursor = send[r].data();
          for (const auto &e : send_lists[r])
            {
              const GhostState<dim> s = ghost_state(p, e.index, e.shift);
              std::memcpy(cursor, &s, sizeof(s));
              cursor += sizeof(s);
            }
        }
    const auto received = exchange_buffers(comm, send);
    for (unsigned int source = 0; source < size; ++source)
      if (source != my_rank)
        {
          if (received[source].size() !=
              receive_count[source] * sizeof(GhostState<dim>))
            throw std::logic_error(
              "ParticleExchange::update_ghosts(): ghost counts changed");
          const char *cursor = received[source].data();
          for (unsigned int k = 0; k < receive_count[source]; ++k)
            set_ghost_state(p,
                            receive_start[source] + k,
                            get<GhostState<dim>>(cursor));
        }
  }



  template class ParticleExchange<2>;
  template class ParticleExchange<3>;
} // namespace MeltDEM::DEM
