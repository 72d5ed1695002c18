#include <meltdem/coupling/wall_solids.h>

#include <deal.II/lac/vector.h>

#include <algorithm>
#include <string>

namespace MeltDEM::Coupling
{
  template <int dim>
  WallSolids<dim>::Solid::Solid(std::unique_ptr<DEM::Wall<dim>> wall)
    : wall(std::move(wall))
  {
  }



  template <int dim>
  double
  WallSolids<dim>::Solid::signed_distance(const Point<dim> &x) const
  {
    Tensor<1, dim> normal;
    return wall->distance(x, normal);
  }



  template <int dim>
  Tensor<1, dim>
  WallSolids<dim>::Solid::velocity(const Point<dim> &x) const
  {
    return wall->velocity_at(x);
  }



  template <int dim>
  WallSolids<dim>::WallSolids(const std::vector<DEM::WallData> &walls,
                              const unsigned int                n_materials,
                              const double                      time)
  {
    for (unsigned int w = 0; w < walls.size(); ++w)
      list.push_back(std::make_unique<Solid>(
        walls[w].create<dim>("Walls/wall " + std::to_string(w), n_materials)));
    set_time(time);
  }



  template <int dim>
  void
  WallSolids<dim>::set_time(const double t)
  {
    for (auto &s : list)
      s->wall->set_time(t);
  }



  template <int dim>
  std::vector<const Flow::SolidRegion<dim> *>
  WallSolids<dim>::solids() const
  {
    std::vector<const Flow::SolidRegion<dim> *> pointers;
    for (const auto &s : list)
      pointers.push_back(s.get());
    return pointers;
  }



  namespace
  {
    /// WallSolids::face_velocity().
    template <int dim>
    class FaceVelocity : public Function<dim>
    {
    public:
      FaceVelocity(const Flow::ObstacleSet<dim>         &set,
                   const std::shared_ptr<Function<dim>> &face)
        : Function<dim>(dim)
        , set(set)
        , face(face)
      {
      }

      void
      vector_value(const Point<dim> &x, Vector<double> &value) const override
      {
        face->set_time(this->get_time());
        face->vector_value(x, value);
        Tensor<1, dim> us;
        const double   chi = std::min(1., set.solids_mask(x, us));
        for (int d = 0; d < dim; ++d)
          value[d] = (1 - chi) * value[d] + chi * us[d];
      }

      double
      value(const Point<dim> &x, const unsigned int component) const override
      {
        Vector<double> v(dim);
        vector_value(x, v);
        return v[component];
      }

    private:
      const Flow::ObstacleSet<dim>  &set;
      std::shared_ptr<Function<dim>> face;
    };
  } // namespace



  template <int dim>
  std::shared_ptr<Function<dim>>
  WallSolids<dim>::face_velocity(const Flow::ObstacleSet<dim>         &set,
                                 const std::shared_ptr<Function<dim>> &face)
  {
    return std::make_shared<FaceVelocity<dim>>(set, face);
  }



  template class WallSolids<2>;
  template class WallSolids<3>;
} // namespace MeltDEM::Coupling
