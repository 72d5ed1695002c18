#ifndef meltdem_flow_block_preconditioner_h
#define meltdem_flow_block_preconditioner_h

#include <meltdem/flow/navier_stokes_data.h>

#include <deal.II/lac/precondition.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/multigrid/mg_coarse.h>
#include <deal.II/multigrid/mg_matrix.h>
#include <deal.II/multigrid/mg_smoother.h>
#include <deal.II/multigrid/multigrid.h>

#include <memory>

#include "cell_coefficients.h"
#include "flow_discretization.h"
#include "periodic_mg_transfer.h"
#include "velocity_level_operator.h"

namespace MeltDEM::Flow
{
  /**
   * The block upper-triangular preconditioner of the saddle-point system
   *   P^{-1} [r_u; r_p] = [A~^{-1} (r_u - B^T p); p],  p = S~^{-1} r_p,
   * with A~^{-1} one geometric multigrid V-cycle of the velocity block
   * (Chebyshev-Jacobi smoothing, float levels) and the Schur complement
   * S~^{-1} = -(M_(1/mu)^{-1} + L_c^{-1}): the pressure mass weighted by
   * 1/mu (Silvester-Wathen) plus, where a penalty or a time derivative adds a
   * reaction sigma, one AMG V-cycle of L_c = -div(c grad),
   * c = 1/(sigma + sigma_0), sigma_0 = mu / L^2 (Cahouet-Chabard with a
   * variable reaction). Built for one set of coefficients (material,
   * obstacles, reaction rate); a change of any of them needs a new one.
   */
  template <int dim, int degree>
  class BlockPreconditioner
  {
  public:
    using Discretization = FlowDiscretization<dim, degree>;

    /// @p fine: the coefficients of the active mesh (for 1/mu); the level
    /// coefficients and L_c are computed here from @p material,
    /// @p obstacles and the reaction rate @p reaction [1/s].
    BlockPreconditioner(const Discretization                &discretization,
                        const CellCoefficients<dim, double> &fine,
                        const NavierStokesData              &data,
                        const MaterialField<dim>            &material,
                        const ObstacleSet<dim>              &obstacles,
                        const double                         reaction);

    void
    vmult(BlockVector &dst, const BlockVector &src) const;

  private:
    using LevelOperator = VelocityLevelOperator<dim, degree, float>;
    using SmootherType =
      PreconditionChebyshev<LevelOperator, DistributedVector<float>>;
    using VelocityPreconditioner =
      PreconditionMG<dim, DistributedVector<float>, PeriodicMGTransfer<dim>>;

    void
    setup_velocity_multigrid(const NavierStokesData &data);

    void
    compute_pressure_mass(const CellCoefficients<dim, double> &fine);

    void
    assemble_pressure_laplace(const NavierStokesData   &data,
                              const MaterialField<dim> &material,
                              const ObstacleSet<dim>   &obstacles,
                              const double              reaction);

    const Discretization        &discretization;
    MGLevelObject<LevelOperator> level_operators;
    mg::SmootherRelaxation<SmootherType, DistributedVector<float>> smoother;
    MGCoarseGridApplySmoother<DistributedVector<float>>            coarse;
    mg::Matrix<DistributedVector<float>>                           matrix;
    MGLevelObject<MatrixFreeOperators::MGInterfaceOperator<LevelOperator>>
                                                         interface_operators;
    mg::Matrix<DistributedVector<float>>                 interface;
    std::unique_ptr<Multigrid<DistributedVector<float>>> multigrid;
    std::unique_ptr<VelocityPreconditioner>              velocity;

    DistributedVector<double> pressure_mass_inverse;
    /// -div(c grad p) and its AMG (only with a reaction somewhere).
    TrilinosWrappers::SparseMatrix    pressure_laplace;
    TrilinosWrappers::PreconditionAMG pressure_amg;
    bool                              use_penalty_schur = false;
    /// scratch vectors of vmult() (no state: overwritten in every call)
    mutable DistributedVector<double> tmp, ptmp;
  };
} // namespace MeltDEM::Flow

#endif
