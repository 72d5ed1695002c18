#ifndef meltdem_coupling_wall_solids_h
#define meltdem_coupling_wall_solids_h

#include <meltdem/dem/wall.h>
#include <meltdem/flow/obstacles.h>

#include <deal.II/base/function.h>

#include <memory>
#include <vector>

namespace MeltDEM::Coupling
{
  using namespace dealii;

  /**
   * The DEM's walls as solids of the flow ("Coupled scene/walls in the
   * flow"): one definition in the prm, two sets of wall objects, the DEM's
   * at the DEM's time and these at the time the flow step ends. The solid is
   * where the wall's signed distance phi (Wall::distance(), positive where
   * particles live) is negative; its velocity is the wall's prescribed
   * one. The flow penalises it as it does the particles (Flow::ObstacleSet:
   * the smoothed band of width w lies inside the solid, so the flow's
   * surface sits about w/2 inside the DEM's).
   */
  template <int dim>
  class WallSolids
  {
  public:
    /// Build the walls of @p walls (the DEM scene's "Walls", @p n_materials
    /// materials), each at time @p time.
    WallSolids(const std::vector<DEM::WallData> &walls,
               const unsigned int                n_materials,
               const double                      time);

    /// Move every wall to time @p t [s].
    void
    set_time(const double t);

    /// The solids for Flow::NavierStokesSolver::set_solids() (valid while
    /// this object lives).
    std::vector<const Flow::SolidRegion<dim> *>
    solids() const;

    /**
     * The velocity prescribed on a box face that a wall may cover:
     * u = (1 - chi) u_face + chi u_s, chi = min(1, the solids' mask of
     * @p set) and u_s their velocity, @p face the face's own (at rest or
     * sheared). Without it a face inside a moving wall would hold the fluid
     * at rest against the penalty, and the discrete field would bend inside
     * the wall's cells instead of meeting the fluid at the wall's velocity
     * (measured: a slab sliding along a face drove a tenth of its
     * velocity into the gap).
     */
    static std::shared_ptr<Function<dim>>
    face_velocity(const Flow::ObstacleSet<dim>         &set,
                  const std::shared_ptr<Function<dim>> &face);

  private:
    /// One DEM wall seen as a solid.
    class Solid : public Flow::SolidRegion<dim>
    {
    public:
      explicit Solid(std::unique_ptr<DEM::Wall<dim>> wall);

      double
      signed_distance(const Point<dim> &x) const override;

      Tensor<1, dim>
      velocity(const Point<dim> &x) const override;

      std::unique_ptr<DEM::Wall<dim>> wall;
    };

    std::vector<std::unique_ptr<Solid>> list;
  };
} // namespace MeltDEM::Coupling

#endif
