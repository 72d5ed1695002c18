#ifndef meltdem_flow_flow_geometry_h
#define meltdem_flow_flow_geometry_h

#include <meltdem/core/rigid_body.h>
#include <meltdem/flow/flow_scene_data.h>
#include <meltdem/flow/hydrodynamic_loads.h>

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>

#include <memory>
#include <set>
#include <vector>

namespace MeltDEM::Flow
{
  /**
   * The scene of a flow run as FlowSceneData describes it, parsed and
   * checked (InputError naming the parameter): the domain and its coarse
   * mesh with boundary ids and periodicity, which boundaries are walls,
   * inflows, free slip or periodic, the inflow profile, the obstacles at
   * the start, gravity, a static drop and the pressure probes; and the
   * refinement towards the obstacles.
   */
  template <int dim>
  class FlowGeometry
  {
  public:
    explicit FlowGeometry(const FlowSceneData &data);

    /// The coarse mesh of the geometry with its boundary ids and the
    /// periodicity of the periodic directions (not refined).
    void
    create_coarse_mesh(parallel::distributed::Triangulation<dim> &mesh) const;

    /// The velocity on the inflow boundaries.
    std::shared_ptr<Function<dim>>
    inflow() const;

    /**
     * Flag the cells one level towards their target: the global level plus
     * @p extra_levels for a cell whose centre lies within max(its diameter,
     * @p margin) of an obstacle's surface. Returns whether any cell changes
     * (all ranks).
     */
    bool
    flag_for_obstacles(parallel::distributed::Triangulation<dim> &mesh,
                       const std::vector<RigidBodyState<dim>>    &obstacles,
                       const unsigned int                         extra_levels,
                       const double margin = 0) const;

    /**
     * After a mesh change: flag for refinement every owned cell whose
     * periodic neighbour across a face is finer (collective; returns
     * whether any rank flagged one). Repeated until it returns false, it
     * leaves equal levels on both sides of every periodic face, which the
     * flow's multigrid needs (FlowDiscretization).
     */
    bool
    flag_periodic_mismatch(
      parallel::distributed::Triangulation<dim> &mesh) const;

    /**
     * The periodic images of @p bodies: every body whose sphere, grown by
     * @p reach [m], crosses a face of a periodic direction, shifted by the
     * period across it (and across the edges and corners where several
     * periodic directions meet). @p origin gets the index into @p bodies
     * of each image. An image's id is its body's plus code << 56 (code
     * = sum_d k_d 3^d for a shift by k_d - 1 periods in direction d), so
     * that an exchange keyed by id keeps them apart; fold_images() adds
     * their loads to their bodies'.
     */
    std::vector<RigidBodyState<dim>>
    periodic_images(const std::vector<RigidBodyState<dim>> &bodies,
                    const double                            reach,
                    std::vector<unsigned int>              &origin) const;

    /// A characteristic speed for the first step (the fluid starts at rest):
    /// the boundary velocity, the shear's, the obstacles' surface speed.
    double
    characteristic_speed() const;

    const FlowSceneData             &data;
    bool                             channel;
    Point<dim>                       lower, upper;
    std::vector<unsigned int>        cells;
    std::vector<RigidBodyState<dim>> obstacles;
    std::set<types::boundary_id>     free_slip, periodic_ids;
    std::vector<unsigned int>        periodic_directions;
    /// Boundaries with u = 0, with the inflow profile.
    std::vector<types::boundary_id> walls, inflow_ids;
    /// The body-fitted cylinder (channel with cylinder), else invalid.
    types::boundary_id      cylinder_id = numbers::invalid_boundary_id;
    Tensor<1, dim>          gravity;
    Point<dim>              drop_centre;
    std::vector<Point<dim>> pressure_points;
  };

  /**
   * Add the summed partial loads of periodic images (FlowGeometry::
   * periodic_images()) to those of their bodies: @p loads holds the
   * bodies, then the images in the order of @p origin; the images' entries
   * are removed. Torques about an image's centre are those about its
   * body's (the same rigid motion shifted by the period).
   */
  template <int dim>
  void
  fold_images(std::vector<PartialLoad<dim>>   &loads,
              const std::vector<unsigned int> &origin);
} // namespace MeltDEM::Flow

#endif
