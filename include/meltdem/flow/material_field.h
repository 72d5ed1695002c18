#ifndef meltdem_flow_material_field_h
#define meltdem_flow_material_field_h

#include <deal.II/base/point.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/tensor.h>
#include <deal.II/grid/tria.h>

#include <functional>
#include <utility>
#include <vector>

namespace MeltDEM::Flow
{
  using namespace dealii;

  /// Density rho [kg/m^3] and dynamic viscosity mu [Pa s] at a point.
  template <int dim>
  using MaterialFunction =
    std::function<std::pair<double, double>(const Point<dim> &)>;

  /**
   * Density, viscosity and (optionally) a force per volume that live on the
   * mesh, e.g. from a level set: the flow solver asks for them cell by cell
   * at its own quadrature points, on the active mesh and on every multigrid
   * level. The solver calls reinit() with its unit-cell quadrature once per
   * setup; the points of every later call are that quadrature's, in its
   * order, mapped to the cell.
   */
  template <int dim>
  class MaterialField
  {
  public:
    virtual ~MaterialField() = default;

    /// The unit-cell quadrature of all later calls.
    virtual void
    reinit(const Quadrature<dim> &quadrature) = 0;

    /**
     * rho and mu at the points @p x of @p cell: an active cell, or with
     * @p level_cell a cell of multigrid level cell->level() (possibly
     * refined; its values come from the level representation of the field).
     */
    virtual void
    values(const typename Triangulation<dim>::cell_iterator &cell,
           const bool                                        level_cell,
           const std::vector<Point<dim>>                    &x,
           std::vector<double>                              &rho,
           std::vector<double>                              &mu) const = 0;

    /// Whether force() contributes.
    virtual bool
    has_force() const
    {
      return false;
    }

    /**
     * Force per volume f [N/m^3] at the points @p x of the active cell
     * @p cell; @p inverse_jacobian[q] = J^{-T} of the mapping there, entry
     * (i, j) = d xi_j / d x_i, so grad f = J^{-T} grad_xi f (for gradients
     * of fields on the unit cell).
     */
    virtual void
    force(const typename Triangulation<dim>::cell_iterator &cell,
          const std::vector<Point<dim>>                    &x,
          const std::vector<Tensor<2, dim>>                &inverse_jacobian,
          std::vector<Tensor<1, dim>>                      &f) const
    {
      (void)cell;
      (void)inverse_jacobian;
      f.assign(x.size(), Tensor<1, dim>());
    }
  };

  /// A MaterialField from a function of the point (same on every level).
  template <int dim>
  class PointwiseMaterial : public MaterialField<dim>
  {
  public:
    explicit PointwiseMaterial(const MaterialFunction<dim> &function)
      : function(function)
    {
    }

    void
    reinit(const Quadrature<dim> &) override
    {
    }

    void
    values(const typename Triangulation<dim>::cell_iterator &,
           const bool,
           const std::vector<Point<dim>> &x,
           std::vector<double>           &rho,
           std::vector<double>           &mu) const override
    {
      rho.resize(x.size());
      mu.resize(x.size());
      for (unsigned int q = 0; q < x.size(); ++q)
        std::tie(rho[q], mu[q]) = function(x[q]);
    }

  private:
    MaterialFunction<dim> function;
  };
} // namespace MeltDEM::Flow

#endif
