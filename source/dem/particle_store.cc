#include <meltdem/dem/particle_store.h>

#include <cmath>
#include <stdexcept>

namespace MeltDEM::DEM
{
  template <int dim>
  ParticleStore<dim>::ParticleStore(const double disk_thickness)
    : thickness(disk_thickness)
  {
  }



  template <int dim>
  unsigned int
  ParticleStore<dim>::add(const ParticleId   new_id,
                          const Point<dim>  &x,
                          const double       r,
                          const double       rho,
                          const unsigned int mat,
                          const Vector      &v,
                          const Axial       &w)
  {
    double m, inertia;
    if constexpr (dim == 3)
      {
        m       = 4. / 3. * M_PI * r * r * r * rho;
        inertia = 0.4 * m * r * r;
      }
    else
      {
        const double h = thickness > 0 ? thickness : 2. * r;
        m              = M_PI * r * r * h * rho;
        inertia        = 0.5 * m * r * r;
      }
    const unsigned int i  = add_state(new_id, x, r, 1. / m, 1. / inertia, mat);
    velocity[i]           = v;
    angular_velocity[i]   = w;
    predicted_velocity[i] = v;
    predicted_angular_velocity[i] = w;
    return i;
  }



  template <int dim>
  unsigned int
  ParticleStore<dim>::add_state(const ParticleId    new_id,
                                const Point<dim>   &x,
                                const double        r,
                                const double        im,
                                const double        ii,
                                const std::uint32_t mat)
  {
    if (size() != owned)
      throw std::logic_error("ParticleStore::add_state() with ghosts present");
    add_ghost_state(new_id, r, im, ii, mat);
    position.back() = x;
    ++owned;
    index_id(owned - 1);
    return owned - 1;
  }



  template <int dim>
  unsigned int
  ParticleStore<dim>::add_ghost_state(const ParticleId    new_id,
                                      const double        r,
                                      const double        im,
                                      const double        ii,
                                      const std::uint32_t mat)
  {
    id.push_back(new_id);
    position.emplace_back();
    radius.push_back(r);
    inverse_mass.push_back(im);
    inverse_inertia.push_back(ii);
    material.push_back(mat);
    velocity.emplace_back();
    angular_velocity.emplace_back();
    predicted_velocity.emplace_back();
    predicted_angular_velocity.emplace_back();
    force.emplace_back();
    torque.emplace_back();
    ghost_source.push_back(-1);
    return size() - 1;
  }



  template <int dim>
  unsigned int
  ParticleStore<dim>::add_ghost_copy(const unsigned int source,
                                     const Vector      &shift)
  {
    id.push_back(id[source]);
    position.push_back(position[source] + shift);
    radius.push_back(radius[source]);
    inverse_mass.push_back(inverse_mass[source]);
    inverse_inertia.push_back(inverse_inertia[source]);
    material.push_back(material[source]);
    velocity.push_back(velocity[source]);
    angular_velocity.push_back(angular_velocity[source]);
    predicted_velocity.push_back(predicted_velocity[source]);
    predicted_angular_velocity.push_back(predicted_angular_velocity[source]);
    force.emplace_back();
    torque.emplace_back();
    ghost_source.push_back(source);
    return size() - 1;
  }



  template <int dim>
  void
  ParticleStore<dim>::resize(const std::size_t n)
  {
    id.resize(n);
    position.resize(n);
    radius.resize(n);
    inverse_mass.resize(n);
    inverse_inertia.resize(n);
    material.resize(n);
    velocity.resize(n);
    angular_velocity.resize(n);
    predicted_velocity.resize(n);
    predicted_angular_velocity.resize(n);
    force.resize(n);
    torque.resize(n);
    ghost_source.resize(n);
  }



  template <int dim>
  void
  ParticleStore<dim>::clear_ghosts()
  {
    resize(owned);
  }



  template <int dim>
  template <typename T>
  void
  ParticleStore<dim>::apply_permutation(
    std::vector<T>                  &data,
    const std::vector<unsigned int> &new_to_old)
  {
    std::vector<T> sorted(new_to_old.size());
    for (std::size_t k = 0; k < new_to_old.size(); ++k)
      sorted[k] = data[new_to_old[k]];
    data.swap(sorted);
  }



  template <int dim>
  void
  ParticleStore<dim>::permute(const std::vector<unsigned int> &new_to_old)
  {
    if (size() != owned || new_to_old.size() > owned)
      throw std::logic_error("ParticleStore::permute(): wrong size or ghosts");
    apply_permutation(id, new_to_old);
    apply_permutation(position, new_to_old);
    apply_permutation(radius, new_to_old);
    apply_permutation(inverse_mass, new_to_old);
    apply_permutation(inverse_inertia, new_to_old);
    apply_permutation(material, new_to_old);
    apply_permutation(velocity, new_to_old);
    apply_permutation(angular_velocity, new_to_old);
    apply_permutation(predicted_velocity, new_to_old);
    apply_permutation(predicted_angular_velocity, new_to_old);
    apply_permutation(force, new_to_old);
    apply_permutation(torque, new_to_old);
    apply_permutation(ghost_source, new_to_old);
    owned = new_to_old.size();
    rebuild_id_index();
  }



  template <int dim>
  void
  ParticleStore<dim>::index_id(const unsigned int i)
  {
    if (2 * std::size_t(owned) > id_slots.size())
      {
        rebuild_id_index(); // grows the table, i included
        return;
      }
    std::size_t s = home_slot(id[i]);
    while (id_slots[s] != 0)
      s = (s + 1) & (id_slots.size() - 1);
    id_slots[s] = i + 1;
  }



  template <int dim>
  void
  ParticleStore<dim>::rebuild_id_index()
  {
    std::size_t size = 16;
    slot_bits        = 4;
    while (size < 2 * std::size_t(owned))
      {
        size *= 2;
        ++slot_bits;
      }
    id_slots.assign(size, 0);
    for (unsigned int i = 0; i < owned; ++i)
      {
        std::size_t s = home_slot(id[i]);
        while (id_slots[s] != 0)
          s = (s + 1) & (size - 1);
        id_slots[s] = i + 1;
      }
  }



  template <int dim>
  void
  ParticleStore<dim>::remove(const std::vector<bool> &flags)
  {
    if (size() != owned || flags.size() != owned)
      throw std::logic_error("ParticleStore::remove(): wrong size or ghosts");
    std::vector<unsigned int> keep;
    for (unsigned int i = 0; i < owned; ++i)
      if (!flags[i])
        keep.push_back(i);
    permute(keep);
  }



  template <int dim>
  double
  ParticleStore<dim>::density(const unsigned int i) const
  {
    const double r = radius[i];
    if constexpr (dim == 3)
      return mass(i) / (4. / 3. * M_PI * r * r * r);
    else
      return mass(i) / (M_PI * r * r * (thickness > 0 ? thickness : 2. * r));
  }



  template <int dim>
  int
  ParticleStore<dim>::find(const ParticleId wanted) const
  {
    if (id_slots.empty())
      return -1;
    for (std::size_t s = home_slot(wanted);;
         s             = (s + 1) & (id_slots.size() - 1))
      {
                    const unsigned int entry = id_slots[s];
                    if (entry == 0)
          return -1;
        if (id[entry - 1] == wanted)
          return static_cast<int>(entry - 1);
      }
  }



  template class ParticleStore<2>;
  template class ParticleStore<3>;
} // namespace MeltDEM::DEM
