#ifndef meltdem_flow_flow_discretization_h
#define meltdem_flow_flow_discretization_h

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_block_vector.h>
#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/multigrid/mg_constrained_dofs.h>
#include <deal.II/multigrid/mg_transfer_matrix_free.h>

#include <map>
#include <memory>
#include <set>
#include <tuple>
#include <vector>

#include "periodic_mg_transfer.h"

namespace MeltDEM::Flow
{
  using namespace dealii;

  template <typename Number>
  using DistributedVector = LinearAlgebra::distributed::Vector<Number>;
  using BlockVector       = LinearAlgebra::distributed::BlockVector<double>;

  /// The boundary conditions of a flow solver, by boundary id.
  template <int dim>
  struct BoundaryConditions
  {
    /// Prescribed velocity (evaluated at the time of each solve).
    std::map<types::boundary_id, std::shared_ptr<Function<dim>>> dirichlet;
    /// u . n = 0, zero tangential traction (plane, axis-normal faces).
    std::set<types::boundary_id> free_slip;
    /// Periodic pairs (lower id, upper id, direction).
    std::vector<std::tuple<types::boundary_id, types::boundary_id, int>>
      periodic;
  };

  /**
   * The Taylor-Hood spaces Q_k / Q_{k-1} on a distributed mesh and everything
   * that depends only on the mesh and the boundary conditions: DoFs,
   * constraints (hanging nodes, periodicity, homogeneous Dirichlet and
   * no-normal-flux rows), the MatrixFree data of the active mesh with three
   * DoF views (u_constrained, u_plain: velocity without boundary rows,
   * p_index), and the multigrid hierarchy of the velocity (level MatrixFree
   * data in float, level constraints, transfer). Rebuilt by setup() after
   * every mesh change.
   */
  template <int dim, int degree>
  class FlowDiscretization
  {
  public:
    static_assert(degree >= 2, "Taylor-Hood needs a velocity degree >= 2");
    static constexpr unsigned int u_constrained = 0, u_plain = 1, p_index = 2;

    FlowDiscretization(const parallel::distributed::Triangulation<dim> &mesh,
                       const BoundaryConditions<dim> &boundary_conditions);

    /// DoFs, constraints, matrix-free data, multigrid hierarchy; checks the
    /// boundary conditions against the mesh (InputError).
    void
    setup();

    /// Size @p v: block 0 velocity (u_constrained), block 1 pressure.
    void
    initialize(BlockVector &v) const;

    /**
     * @p v (laid out for u_constrained) copied into the layout of u_plain,
     * ghosted. FEEvaluation indexes a vector's ghosts by the layout of its
     * own DoF index; the two differ when periodic partners on other ranks
     * are needed by one view only (a periodic DoF on a Dirichlet face).
     */
    DistributedVector<double>
    plain_copy(const DistributedVector<double> &v) const;

    /// @p v in a layout with every locally relevant DoF of @p dof ghosted.
    static DistributedVector<double>
    relevant_copy(const DistributedVector<double> &v,
                  const DoFHandler<dim>           &dof);

    /// The lifting u_D of the Dirichlet values at the functions' current
    /// time (hanging nodes resolved) into @p lift, a zero vector of the
    /// velocity layout (block 0 of initialize()).
    void
    dirichlet_lifting(DistributedVector<double> &lift) const;

    /// The do-nothing (outflow) boundaries: those without a condition.
    std::set<types::boundary_id>
    outflow_ids() const;

    /// Add the periodicity constraints of the boundary conditions on @p dof.
    void
    make_periodicity_constraints(const DoFHandler<dim>     &dof,
                                 AffineConstraints<double> &c) const;

    const parallel::distributed::Triangulation<dim> &mesh;
    const BoundaryConditions<dim>                   &boundary;
    MappingQ<dim>                                    mapping;
    FESystem<dim>                                    fe_u;
    FE_Q<dim>                                        fe_p;
    DoFHandler<dim>                                  dof_u, dof_p;
    AffineConstraints<double> constraints_u, plain_u, constraints_p;
    MatrixFree<dim, double>   mf;
    /// Smallest cell size h (edge length).
    double h_min = 0;
    /// No outflow boundary: the pressure is fixed by a zero mean.
    bool pressure_nullspace = false;

    MGConstrainedDoFs                                      mg_constrained;
    MGLevelObject<std::shared_ptr<MatrixFree<dim, float>>> mg_data;
    std::unique_ptr<PeriodicMGTransfer<dim>>               mg_transfer;

  private:
    /// Boundary ids of the mesh (all ranks).
    std::set<types::boundary_id>
    mesh_boundary_ids() const;

    void
    add_level_periodicity_constraints(const unsigned int         level,
                                      AffineConstraints<double> &c) const;

    void
    check_boundary_conditions() const;
  };
} // namespace MeltDEM::Flow

#endif
