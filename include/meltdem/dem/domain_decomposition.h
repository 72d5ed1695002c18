#ifndef meltdem_dem_domain_decomposition_h
#define meltdem_dem_domain_decomposition_h

#include <meltdem/dem/particle_store.h>

#include <deal.II/base/mpi.h>

#include <array>
#include <functional>
#include <vector>

namespace MeltDEM::DEM
{
  /// The box the particles live in and its periodic directions.
  template <int dim>
  struct DomainGeometry
  {
    Point<dim>            lower, upper;
    std::array<bool, dim> periodic{};

    double
    length(const int d) const
    {
      return upper[d] - lower[d];
    }
  };

  /**
   * Cartesian decomposition of the domain over the ranks of a communicator:
   * a grid of n_0 x n_1 (x n_2) boxes, one per rank, whose cut planes are
   * placed at quantiles of the particle coordinates (balance()). With one
   * rank the single box is the domain; periodic directions then connect the
   * box to itself (periodic images). The process grid minimises the cut area
   * for the domain's aspect ratio.
   */
  template <int dim>
  class DomainDecomposition
  {
  public:
    DomainDecomposition(const MPI_Comm             comm,
                        const DomainGeometry<dim> &geometry);

    const DomainGeometry<dim> &
    geometry() const
    {
      return domain;
    }

    MPI_Comm
    communicator() const
    {
      return comm;
    }

    unsigned int
    rank() const
    {
      return my_rank;
    }

    unsigned int
    n_ranks() const
    {
      return size;
    }

    /// Boxes per direction.
    const std::array<unsigned int, dim> &
    grid() const
    {
      return n;
    }

    /// Place the cut planes at the quantiles of the owned particles of all
    /// ranks (collective).
    void
    balance(const ParticleStore<dim> &particles);

    /// Set the cut planes: cuts[d] has n_d + 1 increasing entries from lower
    /// to upper.
    void
    set_cuts(const std::array<std::vector<double>, dim> &cuts);

    const std::array<std::vector<double>, dim> &
    get_cuts() const
    {
      return cut;
    }

    /// Rank of the box containing @p x (inside the domain).
    unsigned int
    owner(const Point<dim> &x) const;

    /// Whether @p x lies in this rank's box.
    bool
    is_local(const Point<dim> &x) const
    {
      return owner(x) == my_rank;
    }

    /**
     * Call @p f(rank, shift) for every box (rank) that lies closer than
     * @p reach to x + shift in every direction, shift being zero or a
     * periodic translation, except this rank's own box without shift.
     */
    void
    for_each_box_near(
      const Point<dim>                                                &x,
      const double                                                     reach,
      const std::function<void(unsigned int, const Tensor<1, dim> &)> &f) const;

    /// Map a position into the domain along the periodic directions.
    Point<dim>
    wrap(const Point<dim> &x) const;

    /// Whether @p x is outside the domain along a non-periodic direction.
    bool
    is_outside(const Point<dim> &x) const;

  private:
    MPI_Comm                             comm;
    unsigned int                         my_rank, size;
    DomainGeometry<dim>                  domain;
    std::array<unsigned int, dim>        n;
    std::array<unsigned int, dim>        my_coordinates;
    std::array<std::vector<double>, dim> cut;

    unsigned int
    interval(const double x, const int d) const;
  };
} // namespace MeltDEM::DEM

#endif
