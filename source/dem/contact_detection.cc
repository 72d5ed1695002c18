#include <meltdem/dem/contact_detection.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace MeltDEM::DEM
{
  namespace
  {
    /// Uniform grid of bins covering a box, with clamping for points outside.
    template <int dim>
    struct BinGrid
    {
      Point<dim>                lower;
      std::array<double, dim>   inverse_size;
      std::array<unsigned, dim> n;
      unsigned int              total = 1;

      unsigned int
      coordinate(const double x, const int d) const
      {
        const double c = std::floor((x - lower[d]) * inverse_size[d]);
        if (!(c > 0))
          return 0;
        return std::min(static_cast<unsigned int>(c), n[d] - 1);
      }

      unsigned int
      index(const Point<dim> &x) const
      {
        unsigned int b = 0;
        for (int d = dim - 1; d >= 0; --d)
          b = b * n[d] + coordinate(x[d], d);
        return b;
      }
    };
  } // namespace



  template <int dim>
  ContactDetection<dim>::ContactDetection(const double skin,
                                          const double interaction_gap,
                                          const bool   store_springs)
    : skin_width(skin)
    , gap(interaction_gap)
    , with_springs(store_springs)
  {
  }



  template <int dim>
  bool
  ContactDetection<dim>::needs_rebuild(
    const double                                   max_displacement,
    const std::vector<std::unique_ptr<Wall<dim>>> &walls) const
  {
    if (builds == 0 || !(max_displacement < std::numeric_limits<double>::max()))
      return true;
    if (2. * max_displacement > skin_width)
      return true;
    for (unsigned int w = 0; w < walls.size(); ++w)
      if (walls[w]->is_moving())
        {
          const double wall_displacement =
            (walls[w]->travelled_distance() - wall_path_reference[w]) +
            (walls[w]->turned_angle() - wall_angle_reference[w]) *
              wall_reach[w];
          if (max_displacement + wall_displacement > skin_width)
            return true;
        }
    return false;
  }



  template <int dim>
  void
  ContactDetection<dim>::build(
    ParticleStore<dim>                            &p,
    const std::vector<std::unique_ptr<Wall<dim>>> &walls,
    const std::vector<bool>                       *lost,
    const GhostMaker                              &make_ghosts,
    const bool                                     sort)
  {
    const unsigned int n_old = p.n_owned();

    // 1. Springs of the old lists, keyed by the particle ids of the pair.
    std::vector<unsigned int>   record_start;
    std::vector<ParticleId>     record_id;
    std::vector<Tensor<1, dim>> record_spring;
    const bool                  have_old_pairs =
      with_springs && pair_list.offsets.size() == n_old + 1;
    if (have_old_pairs)
      {
        record_start.assign(n_old + 1, 0);
        for (unsigned int i = 0; i < n_old; ++i)
          {
            record_start[i + 1] = record_start[i];
            for (unsigned int k = pair_list.offsets[i];
                 k < pair_list.offsets[i + 1];
                 ++k)
              if (pair_list.springs[k].norm_square() > 0)
                {
                  record_id.push_back(p.id[pair_list.partners[k]]);
                  record_spring.push_back(pair_list.springs[k]);
                  ++record_start[i + 1];
                }
          }
      }
    std::vector<std::vector<int>>     wall_entry_of_old(walls.size());
    std::vector<WallContactList<dim>> old_wall_lists;
    if (with_springs && wall_contact_lists.size() == walls.size())
      {
        old_wall_lists.swap(wall_contact_lists);
        for (unsigned int w = 0; w < walls.size(); ++w)
          {
            wall_entry_of_old[w].assign(n_old, -1);
            for (unsigned int k = 0; k < old_wall_lists[w].particles.size();
                 ++k)
              if (old_wall_lists[w].particles[k] < n_old)
                wall_entry_of_old[w][old_wall_lists[w].particles[k]] = k;
          }
      }
    p.clear_ghosts();

    // 2. The bin grid over the owned particles, widened by one cutoff for
    //    the ghosts.
    double     r_max = 0;
    Point<dim> lo, hi;
    for (int d = 0; d < dim; ++d)
      {
        lo[d] = std::numeric_limits<double>::max();
        hi[d] = -std::numeric_limits<double>::max();
      }
    for (unsigned int i = 0; i < n_old; ++i)
      if (lost == nullptr || !(*lost)[i])
        {
          r_max = std::max(r_max, p.radius[i]);
          for (int d = 0; d < dim; ++d)
            {
              lo[d] = std::min(lo[d], p.position[i][d]);
              hi[d] = std::max(hi[d], p.position[i][d]);
            }
        }
    pair_cutoff = 2. * r_max + skin_width + gap;
    if (!(lo[0] <= hi[0]))
      {
        lo = Point<dim>();
        hi = Point<dim>();
      }
    BinGrid<dim> grid;
    double       bin_size = pair_cutoff;
    for (;;)
      {
        grid.total = 1;
        for (int d = 0; d < dim; ++d)
          {
            grid.lower[d]       = lo[d] - pair_cutoff;
            const double extent = hi[d] - lo[d] + 2. * pair_cutoff;
            grid.n[d] =
              std::max(1u, static_cast<unsigned int>(extent / bin_size));
            grid.inverse_size[d] = grid.n[d] / extent;
            grid.total *= grid.n[d];
          }
        // sparse scenes: never more bins than a few per particle
        if (grid.total <= 4 * n_old + 64)
          break;
        bin_size *= 1.25;
      }

    // 3. Sort the remaining owned particles by bin (counting sort).
    bin_start.assign(grid.total + 1, 0);
    bin_of.resize(n_old);
    for (unsigned int i = 0; i < n_old; ++i)
      if (lost == nullptr || !(*lost)[i])
        {
          bin_of[i] = grid.index(p.position[i]);
          ++bin_start[bin_of[i] + 1];
        }
    for (unsigned int b = 0; b < grid.total; ++b)
      bin_start[b + 1] += bin_start[b];
    const unsigned int n = bin_start[grid.total];
    new_to_old.resize(n);
    if (sort)
      {
        std::vector<unsigned int> fill(bin_start.begin(), bin_start.end() - 1);
        for (unsigned int i = 0; i < n_old; ++i)
          if (lost == nullptr || !(*lost)[i])
            new_to_old[fill[bin_of[i]]++] = i;
      }
    else
      {
        unsigned int k = 0;
        for (unsigned int i = 0; i < n_old; ++i)
          if (lost == nullptr || !(*lost)[i])
            new_to_old[k++] = i;
      }
    p.permute(new_to_old);

    // 4. Ghosts, then all local particles into the bins.
    if (make_ghosts)
      make_ghosts(p, pair_cutoff);
    const unsigned int n_local = p.size();
    bin_of.resize(n_local);
    bin_start.assign(grid.total + 1, 0);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        bin_of[i] = grid.index(p.position[i]);
        ++bin_start[bin_of[i] + 1];
      }
    for (unsigned int b = 0; b < grid.total; ++b)
      bin_start[b + 1] += bin_start[b];
    bin_members.resize(n_local);
    {
      std::vector<unsigned int> fill(bin_start.begin(), bin_start.end() - 1);
      for (unsigned int i = 0; i < n_local; ++i)
        bin_members[fill[bin_of[i]]++] = i;
    }

    // 5. Pairs within R_i + R_j + skin + gap, j > i.
    pair_list.offsets.assign(n + 1, 0);
    pair_list.partners.clear();
    const double extra = skin_width + gap;
    for (unsigned int i = 0; i < n; ++i)
      {
        const Point<dim>    &x = p.position[i];
        std::array<int, dim> c;
        for (int d = 0; d < dim; ++d)
          c[d] = grid.coordinate(x[d], d);
        const std::size_t    first = pair_list.partners.size();
        std::array<int, dim> lower_c, upper_c;
        for (int d = 0; d < dim; ++d)
          {
            lower_c[d] = std::max(c[d] - 1, 0);
            upper_c[d] = std::min(c[d] + 1, static_cast<int>(grid.n[d]) - 1);
          }
        const auto visit_bin = [&](const unsigned int b) {
          for (unsigned int m = bin_start[b]; m < bin_start[b + 1]; ++m)
            {
              const unsigned int j = bin_members[m];
              if (j <= i)
                continue;
              const double reach = p.radius[i] + p.radius[j] + extra;
              if ((p.position[j] - x).norm_square() < reach * reach)
                pair_list.partners.push_back(j);
            }
        };
        if constexpr (dim == 2)
          {
            for (int b1 = lower_c[1]; b1 <= upper_c[1]; ++b1)
              for (int b0 = lower_c[0]; b0 <= upper_c[0]; ++b0)
                visit_bin(b1 * grid.n[0] + b0);
          }
        else
          {
            for (int b2 = lower_c[2]; b2 <= upper_c[2]; ++b2)
              for (int b1 = lower_c[1]; b1 <= upper_c[1]; ++b1)
                for (int b0 = lower_c[0]; b0 <= upper_c[0]; ++b0)
                  visit_bin((b2 * grid.n[1] + b1) * grid.n[0] + b0);
          }
        std::sort(pair_list.partners.begin() + first, pair_list.partners.end());
        pair_list.offsets[i + 1] = pair_list.partners.size();
      }

    // 6. Carry the springs over: from the record of i, else (negated) from
    //    the record of j or of the owned particle a ghost j copies.
    if (with_springs)
      {
        pair_list.springs.assign(pair_list.partners.size(), Tensor<1, dim>());
        if (have_old_pairs)
          {
            const auto find =
              [&](const unsigned int old_index,
                  const ParticleId   partner) -> const Tensor<1, dim> * {
              for (unsigned int r = record_start[old_index];
                   r < record_start[old_index + 1];
                   ++r)
                if (record_id[r] == partner)
                  return &record_spring[r];
              return nullptr;
            };
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int k = pair_list.offsets[i];
                   k < pair_list.offsets[i + 1];
                   ++k)
                {
                  const unsigned int j = pair_list.partners[k];
                  if (const auto *s = find(new_to_old[i], p.id[j]))
                    {
                      pair_list.springs[k] = *s;
                      continue;
                    }
                  const int owner =
                    j < n ? static_cast<int>(j) : p.ghost_source[j];
                  if (owner >= 0)
                    if (const auto *s = find(new_to_old[owner], p.id[i]))
                      pair_list.springs[k] = -(*s);
                }
          }
      }
    else
      pair_list.springs.clear();

    // 7. Wall candidates.
    wall_contact_lists.resize(walls.size());
    wall_path_reference.resize(walls.size());
    wall_angle_reference.resize(walls.size());
    wall_reach.resize(walls.size());
    for (unsigned int w = 0; w < walls.size(); ++w)
      {
        WallContactList<dim> &list = wall_contact_lists[w];
        list.particles.clear();
        list.springs.clear();
        Tensor<1, dim> normal;
        double         reach = 0;
        for (unsigned int i = 0; i < n; ++i)
          {
            if (walls[w]->get_motion().angular_velocity.norm() > 0)
              reach =
                std::max(reach,
                         (p.position[i] - walls[w]->current_center()).norm());
            if (walls[w]->distance(p.position[i], normal) < p.radius[i] + extra)
              {
                list.particles.push_back(i);
                if (with_springs)
                  {
                    const int old_entry = wall_entry_of_old[w].empty() ?
                                            -1 :
                                            wall_entry_of_old[w][new_to_old[i]];
                    list.springs.push_back(
                      old_entry >= 0 ? old_wall_lists[w].springs[old_entry] :
                                       Tensor<1, dim>());
                  }
              }
          }
        wall_path_reference[w]  = walls[w]->travelled_distance();
        wall_angle_reference[w] = walls[w]->turned_angle();
        wall_reach[w]           = reach + r_max + 2. * skin_width + gap;
      }

    x_reference.assign(p.position.begin(), p.position.begin() + n);
    ++builds;
  }



  template <int dim>
  std::size_t
  ContactDetection<dim>::memory_consumption() const
  {
    std::size_t bytes = pair_list.offsets.capacity() * sizeof(unsigned int) +
                        pair_list.partners.capacity() * sizeof(unsigned int) +
                        pair_list.springs.capacity() * sizeof(Tensor<1, dim>) +
                        x_reference.capacity() * sizeof(Point<dim>) +
                        (bin_of.capacity() + bin_start.capacity() +
                         bin_members.capacity() + new_to_old.capacity()) *
                          sizeof(unsigned int);
    for (const auto &list : wall_contact_lists)
      bytes += list.particles.capacity() * sizeof(unsigned int) +
               list.springs.capacity() * sizeof(Tensor<1, dim>);
    return bytes;
  }



  template class ContactDetection<2>;
  template class ContactDetection<3>;
} // namespace MeltDEM::DEM
