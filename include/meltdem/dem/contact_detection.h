#ifndef meltdem_dem_contact_detection_h
#define meltdem_dem_contact_detection_h

#include <meltdem/dem/particle_store.h>
#include <meltdem/dem/wall.h>

#include <functional>
#include <memory>
#include <vector>

namespace MeltDEM::DEM
{
  /**
   * Verlet list of particle pairs in compressed row form: the partners of
   * owned particle i are partners[offsets[i] ... offsets[i+1]), each with
   * j > i, so that every owned-owned pair appears once and every
   * owned-ghost pair once, at the owned particle. springs[k] is the
   * tangential displacement of entry k (for the motion of i relative to j),
   * present only when some pair has friction.
   */
  template <int dim>
  struct PairList
  {
    std::vector<unsigned int>   offsets;
    std::vector<unsigned int>   partners;
    std::vector<Tensor<1, dim>> springs;

    std::size_t
    size() const
    {
      return partners.size();
    }
  };

  /// Candidates of one wall: particles near it, with their tangential springs.
  template <int dim>
  struct WallContactList
  {
    std::vector<unsigned int>   particles;
    std::vector<Tensor<1, dim>> springs;
  };

  /**
   * Contact detection in O(N): particles are binned on a uniform grid of
   * spacing >= 2 R_max + skin + g* (g*: cohesion range), so every pair closer
   * than R_i + R_j + skin + g* lies in neighbouring bins, whatever the size
   * ratio. The lists hold every pair closer than R_i + R_j + skin + g* and
   * every particle with phi < R + skin + g* of each wall; they remain valid
   * until a particle has moved more than skin/2 (pairs), or a particle and
   * a wall together more than skin (walls): needs_rebuild(). On each build
   * the owned particles are sorted by bin (contact partners close in memory)
   * and the tangential springs carried over by particle id.
   */
  template <int dim>
  class ContactDetection
  {
  public:
    /**
     * @param skin              Verlet skin [m], > 0
     * @param interaction_gap   largest gap at which a force acts (cohesion) [m]
     * @param store_springs     keep tangential springs (friction present)
     */
    ContactDetection(const double skin,
                     const double interaction_gap,
                     const bool   store_springs);

    /// Hook that appends ghosts (periodic images, particles of other
    /// ranks) to a store whose owned particles have just been sorted.
    using GhostMaker = std::function<void(ParticleStore<dim> &, double cutoff)>;

    /**
     * Rebuild the lists for the current positions; with @p sort, first
     * reorder the owned particles by bin. Owned particles flagged in @p lost
     * (if given, size n_owned()) are removed from the store.
     */
    void
    build(ParticleStore<dim>                            &particles,
          const std::vector<std::unique_ptr<Wall<dim>>> &walls,
          const std::vector<bool>                       *lost        = nullptr,
          const GhostMaker                              &make_ghosts = {},
          const bool                                     sort        = true);

    /// Largest distance between two particle centres that can interact:
    /// 2 R_max + skin + g* at the last build.
    double
    cutoff() const
    {
      return pair_cutoff;
    }

    /**
     * Whether the lists may miss a contact at the next force evaluation,
     * given the largest displacement of any owned particle since the last
     * build (see displacement_since_build()).
     */
    bool
    needs_rebuild(const double max_displacement,
                  const std::vector<std::unique_ptr<Wall<dim>>> &walls) const;

    /// Positions at the last build, indexed like the owned particles.
    const std::vector<Point<dim>> &
    reference_positions() const
    {
      return x_reference;
    }

    PairList<dim> &
    pairs()
    {
      return pair_list;
    }
    const PairList<dim> &
    pairs() const
    {
      return pair_list;
    }

    std::vector<WallContactList<dim>> &
    wall_lists()
    {
      return wall_contact_lists;
    }
    const std::vector<WallContactList<dim>> &
    wall_lists() const
    {
      return wall_contact_lists;
    }

    double
    skin() const
    {
      return skin_width;
    }

    unsigned long
    n_builds() const
    {
      return builds;
    }

    /// Bytes held by the lists and the bins.
    std::size_t
    memory_consumption() const;

  private:
    const double skin_width;
    const double gap;
    const bool   with_springs;

    PairList<dim>                     pair_list;
    std::vector<WallContactList<dim>> wall_contact_lists;
    std::vector<Point<dim>>           x_reference;
    std::vector<double>               wall_path_reference;
    std::vector<double>               wall_angle_reference;
    std::vector<double>               wall_reach;
    unsigned long                     builds      = 0;
    double                            pair_cutoff = 0;

    // scratch space of the build, kept to avoid reallocation
    std::vector<unsigned int> bin_of, bin_start, bin_members, new_to_old;
  };
} // namespace MeltDEM::DEM

#endif
