#include "block_preconditioner.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/tools.h>
#include <deal.II/numerics/vector_tools.h>

#include "saddle_point_operator.h"

namespace MeltDEM::Flow
{
  template <int dim, int degree>
  BlockPreconditioner<dim, degree>::BlockPreconditioner(
    const Discretization                &discretization,
    const CellCoefficients<dim, double> &fine,
    const NavierStokesData              &data,
    const MaterialField<dim>            &material,
    const ObstacleSet<dim>              &obstacles,
    const double                         reaction)
    : discretization(discretization)
  {
    const auto &mg_data = discretization.mg_data;
    level_operators.resize(mg_data.min_level(), mg_data.max_level());
    // Without a reaction term and without Dirichlet boundaries (periodic or
    // free-slip everywhere, steady Stokes) a level operator is singular
    // wherever an obstacle's penalty misses that level's quadrature points:
    // its constant velocities have no restoring term, and the Chebyshev
    // smoother's eigenvalue estimate (CG) broke down there (NaN; measured
    // for a sphere at (0.3, 0.3, 0.3) in a periodic unit box on 8^3 cells).
    // The preconditioner then gets the reaction mu / L^2 (L the domain's
    // extent), below the Laplacian's smallest nonzero eigenvalue
    // (4 pi^2 mu / L^2); the operator itself is unchanged.
    const double level_reaction =
      reaction > 0 || !discretization.boundary.dirichlet.empty() ?
        reaction :
        data.viscosity /
          std::pow(GridTools::volume(discretization.mesh), 2. / dim);
    for (unsigned int level = mg_data.min_level(); level <= mg_data.max_level();
         ++level)
      {
        level_operators[level].initialize(mg_data[level],
                                          discretization.mg_constrained,
                                          level);
        level_operators[level].set_coefficients(data.symmetric_gradient,
                                                data.penalty,
                                                material,
                                                obstacles,
                                                level_reaction);
        level_operators[level].compute_diagonal();
      }
    compute_pressure_mass(fine);
    use_penalty_schur = !obstacles.states().empty() || reaction > 0;
    if (use_penalty_schur)
      assemble_pressure_laplace(data, material, obstacles, reaction);
    setup_velocity_multigrid(data);
  }



  template <int dim, int degree>
  void
  BlockPreconditioner<dim, degree>::setup_velocity_multigrid(
    const NavierStokesData &data)
  {
    MGLevelObject<typename SmootherType::AdditionalData> smoother_data(
      level_operators.min_level(),
      level_operators.max_level());
    for (unsigned int level = level_operators.min_level();
         level <= level_operators.max_level();
         ++level)
      {
        if (level > 0)
          {
            smoother_data[level].smoothing_range     = 20.;
            smoother_data[level].degree              = data.smoother_degree;
            smoother_data[level].eig_cg_n_iterations = 12;
          }
        else
          {
            smoother_data[0].smoothing_range = 1e-3;
            smoother_data[0].degree          = numbers::invalid_unsigned_int;
            smoother_data[0].eig_cg_n_iterations = level_operators[0].m();
          }
        smoother_data[level].preconditioner =
          level_operators[level].get_matrix_diagonal_inverse();
      }
    smoother.initialize(level_operators, smoother_data);
    coarse.initialize(smoother);
    matrix.initialize(level_operators);
    interface_operators.resize(level_operators.min_level(),
                               level_operators.max_level());
    for (unsigned int level = level_operators.min_level();
         level <= level_operators.max_level();
         ++level)
      interface_operators[level].initialize(level_operators[level]);
    interface.initialize(interface_operators);
    multigrid = std::make_unique<Multigrid<DistributedVector<float>>>(
      matrix,
      coarse,
      *discretization.mg_transfer,
      smoother,
      smoother);
    multigrid->set_edge_matrices(interface, interface);
    velocity =
      std::make_unique<VelocityPreconditioner>(discretization.dof_u,
                                               *multigrid,
                                               *discretization.mg_transfer);
  }



  template <int dim, int degree>
  void
  BlockPreconditioner<dim, degree>::compute_pressure_mass(
    const CellCoefficients<dim, double> &fine)
  {
    discretization.mf.initialize_dof_vector(pressure_mass_inverse,
                                            Discretization::p_index);
    using PressureEval = FEEvaluation<dim, degree - 1, degree + 1, 1, double>;
    const std::function<void(PressureEval &)> mass = [&fine](PressureEval &p) {
      p.evaluate(EvaluationFlags::values);
      const unsigned int cell = p.get_current_cell_index();
      for (unsigned int q = 0; q < p.n_q_points; ++q)
        {
          VectorizedArray<double> inverse_mu = 1.;
          for (unsigned int v = 0; v < VectorizedArray<double>::size(); ++v)
            if (fine.mu(cell, q)[v] > 0)
              inverse_mu[v] = 1. / fine.mu(cell, q)[v];
          p.submit_value(inverse_mu * p.get_value(q), q);
        }
      p.integrate(EvaluationFlags::values);
    };
    MatrixFreeTools::compute_diagonal(discretization.mf,
                                      pressure_mass_inverse,
                                      mass,
                                      Discretization::p_index);
    for (auto &m : pressure_mass_inverse)
      m = m > 0 ? 1. / m : 0.;
  }



  template <int dim, int degree>
  void
  BlockPreconditioner<dim, degree>::assemble_pressure_laplace(
    const NavierStokesData   &data,
    const MaterialField<dim> &material,
    const ObstacleSet<dim>   &obstacles,
    const double              reaction)
  {
    const double extent =
      std::pow(GridTools::volume(discretization.mesh), 1. / dim);
    const double              sigma_0 = data.viscosity / (extent * extent);
    AffineConstraints<double> c;
    {
      IndexSet relevant;
      DoFTools::extract_locally_relevant_dofs(discretization.dof_p, relevant);
      c.reinit(relevant);
      DoFTools::make_hanging_node_constraints(discretization.dof_p, c);
      discretization.make_periodicity_constraints(discretization.dof_p, c);
      for (const auto id : discretization.outflow_ids())
        VectorTools::interpolate_boundary_values(discretization.mapping,
                                                 discretization.dof_p,
                                                 id,
                                                 Functions::ZeroFunction<dim>(),
                                                 c);
      c.close();
    }
    TrilinosWrappers::SparsityPattern sp(
      discretization.dof_p.locally_owned_dofs(),
      discretization.mesh.get_communicator());
    DoFTools::make_sparsity_pattern(discretization.dof_p, sp, c, false);
    sp.compress();
    pressure_laplace.reinit(sp);
    const QGauss<dim>  quadrature(degree + 1);
    FEValues<dim>      fe_values(discretization.mapping,
                            discretization.fe_p,
                            quadrature,
                            update_gradients | update_JxW_values |
                              update_quadrature_points);
    const unsigned int n = discretization.fe_p.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n, n);
    std::vector<types::global_dof_index> indices(n);
    std::vector<unsigned int>            near;
    std::vector<double>                  density, viscosity;
    for (const auto &cell : discretization.dof_p.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell_matrix = 0;
          material.values(cell,
                          false,
                          fe_values.get_quadrature_points(),
                          density,
                          viscosity);
          obstacles.candidates(cell->bounding_box(), near);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              Tensor<1, dim> us;
              const double   chi =
                near.empty() ?
                    0. :
                    obstacles.mask(fe_values.quadrature_point(q), near, us);
              const double coefficient =
                1. / (density[q] * (chi / data.penalty + reaction) + sigma_0);
              for (unsigned int i = 0; i < n; ++i)
                for (unsigned int j = 0; j < n; ++j)
                  cell_matrix(i, j) +=
                    coefficient * fe_values.shape_grad(i, q) *
                    fe_values.shape_grad(j, q) * fe_values.JxW(q);
            }
          cell->get_dof_indices(indices);
          c.distribute_local_to_global(cell_matrix, indices, pressure_laplace);
        }
    pressure_laplace.compress(VectorOperation::add);
    TrilinosWrappers::PreconditionAMG::AdditionalData amg;
    amg.elliptic              = true;
    amg.higher_order_elements = degree > 2;
    amg.smoother_sweeps       = 2;
    amg.aggregation_threshold = 0.02;
    pressure_amg.initialize(pressure_laplace, amg);
  }



  template <int dim, int degree>
  void
  BlockPreconditioner<dim, degree>::vmult(BlockVector       &dst,
                                          const BlockVector &src) const
  {
    // p = S^{-1} r_p with S ~ -M_p / mu
    dst.block(1) = src.block(1);
    dst.block(1).scale(pressure_mass_inverse);
    dst.block(1) *= -1.; // the mass is weighted by 1/mu

    // ... - L_c^{-1} r_p where the penalty dominates
    if (use_penalty_schur)
      {
        if (ptmp.size() == 0)
          ptmp.reinit(src.block(1));
        pressure_amg.vmult(ptmp, src.block(1));
        dst.block(1).add(-1., ptmp);
      }

    if (discretization.pressure_nullspace)
      dst.block(1).add(-dst.block(1).mean_value());
    // u = A^{-1} (r_u - B^T p)
    if (tmp.size() == 0)
      tmp.reinit(src.block(0));
    SaddlePointOperator<dim, degree>::apply_gradient(discretization,
                                                     tmp,
                                                     dst.block(1));
    discretization.constraints_u.set_zero(tmp);
    tmp.sadd(-1., 1., src.block(0));
    velocity->vmult(dst.block(0), tmp);

    discretization.constraints_u.set_zero(dst.block(0));
  }



  template class BlockPreconditioner<2, 2>;
  template class BlockPreconditioner<2, 3>;
  template class BlockPreconditioner<3, 2>;
  template class BlockPreconditioner<3, 3>;
} // namespace MeltDEM::Flow
