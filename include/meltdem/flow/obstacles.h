#ifndef meltdem_flow_obstacles_h
#define meltdem_flow_obstacles_h

#include <meltdem/core/rigid_body.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <vector>

namespace MeltDEM::Flow
{
  using namespace dealii;

  /**
   * A solid with a prescribed motion that the flow sees through the same
   * penalty as the obstacles (a DEM wall in a coupled run): its signed
   * distance d(x) [m], negative inside the solid, and its velocity u(x)
   * [m/s]. ObstacleSet assumes |grad d| <= 1, so that a point farther than
   * d(x) from x lies outside the solid.
   */
  template <int dim>
  class SolidRegion
  {
  public:
    virtual ~SolidRegion() = default;

    virtual double
    signed_distance(const Point<dim> &x) const = 0;

    virtual Tensor<1, dim>
    velocity(const Point<dim> &x) const = 0;
  };

  /**
   * A set of obstacles entering the flow by Brinkman volume penalisation.
   * The indicator of obstacle i is a smoothed Heaviside of the signed
   * distance d = |x - c_i| - R_i over a band of width w inside the sphere,
   *   chi_i(x) = 1 (d <= -w),  (1 - sin(pi (d + w/2) / w)) / 2 (-w < d < 0),
   *   0 (d >= 0),
   * evaluated at quadrature points, so the mask (and the force) varies
   * continuously as an obstacle moves across cells. chi vanishes outside
   * the sphere: an obstacle reaches only the cells its sphere meets. The
   * masked volume is that of the sphere of radius R - w/2 up to
   * O(w^2 / R^2) (see PartialLoad for how the load accounts for it).
   * Obstacles are binned on a uniform grid so that a point or a cell
   * queries only the obstacles near it (cost per cell independent of the
   * number of obstacles).
   *
   * Gap relief (off unless reinit() gets a relief distance delta > 0): the
   * mesh cannot resolve the fluid in a gap narrower than about a cell
   * between an obstacle and a wall or another obstacle, and the penalised
   * field locks it (the obstacle then hovers at a fraction of a cell). With
   * relief, chi_i is multiplied by s(D_j(x)) for every partner j within
   * delta + w of obstacle i, D_j the distance from x to the partner's
   * surface (another sphere, or a wall plane from set_relief_walls()),
   *   s(D) = 0 (D <= delta),  (1 - cos(pi (D - delta) / w)) / 2
   *   (delta < D < delta + w),  1 (D >= delta + w):
   * the mask keeps a fluid gap of at least delta open, and the lubrication
   * model of the coupling supplies what the gap below it adds
   * (doc/coupling.md, "Gap relief").
   *
   * Solids (set_solids()): solid k enters as index n + k (n the number of
   * obstacles) with chi of the same smoothed Heaviside of its signed
   * distance d, the band again inside the solid, and u_s its velocity. They
   * carry no load of their own: loads are those of the obstacles
   * (is_solid()).
   */
  template <int dim>
  class ObstacleSet
  {
  public:
    ObstacleSet() = default;

    /// A wall for the gap relief: the plane through @p point with unit
    /// normal @p normal pointing into the fluid.
    struct ReliefWall
    {
      Point<dim>     point;
      Tensor<1, dim> normal;
    };

    /// Replace the states; @p width is the smoothing width w [m],
    /// @p relief the gap relief's distance delta [m] (0: none).
    void
    reinit(const std::vector<RigidBodyState<dim>> &states,
           const double                            width,
           const double                            relief = 0);

    /// The walls the gap relief keeps a gap to (taking effect at the next
    /// reinit()).
    void
    set_relief_walls(const std::vector<ReliefWall> &walls);

    /// The solids the flow sees beside the obstacles (kept over reinit();
    /// not owned: they must outlive this set and stay at the time the
    /// coefficients were evaluated for).
    void
    set_solids(const std::vector<const SolidRegion<dim> *> &solids);

    /// Whether index @p i of candidates() is a solid, not an obstacle.
    bool
    is_solid(const unsigned int i) const
    {
      return i >= obstacles.size();
    }

    /// The gap relief's distance delta [m] (0: none).
    double
    relief_distance() const
    {
      return relief;
    }

    const std::vector<RigidBodyState<dim>> &
    states() const
    {
      return obstacles;
    }

    double
    width() const
    {
      return band;
    }

    /// chi of obstacle (or solid, is_solid()) @p i at @p x, in [0, 1].
    double
    indicator(const unsigned int i, const Point<dim> &x) const;

    /// Indices of the obstacles and solids whose band can reach into
    /// @p box.
    void
    candidates(const BoundingBox<dim>    &box,
               std::vector<unsigned int> &indices) const;

    /**
     * Combined indicator chi(x) = sum_i chi_i(x) and the chi-weighted
     * obstacle velocity u_s(x) = sum_i chi_i u_i(x) / chi(x), over @p near
     * (from candidates()). Not clipped to 1 where two bands overlap, so that
     * the penalty chi (u - u_s) / eta is exactly the sum of the obstacles'
     * penalties and their forces add up to the momentum removed.
     */

    double
    mask(const Point<dim>                &x,
         const std::vector<unsigned int> &near,
         Tensor<1, dim>                  &obstacle_velocity) const;

    /// The same over the solids alone (all of them).
    double
    solids_mask(const Point<dim> &x, Tensor<1, dim> &solid_velocity) const;

  private:
    /// Fill relief_obstacles and relief_wall_ids.
    void
    find_relief_partners();

    /// s(D) of the gap relief, in [0, 1].
    double
    relief_factor(const double distance) const;

    /// The smoothed Heaviside of the signed distance @p d (band inside).
    double
    heaviside(const double d) const;

    std::vector<RigidBodyState<dim>>      obstacles;
    double                                band   = 0;
    double                                relief = 0;
    std::vector<ReliefWall>               relief_walls;
    std::vector<const SolidRegion<dim> *> solids;
    /// Per obstacle, the obstacles and walls within relief + band of it.
    std::vector<std::vector<unsigned int>> relief_obstacles, relief_wall_ids;
    Point<dim>                             origin;
    double                                 bin_size = 1;
    std::array<unsigned int, dim>          n_bins;
    std::vector<std::vector<unsigned int>> bins;
  };
} // namespace MeltDEM::Flow

#endif
