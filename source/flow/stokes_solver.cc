#include <meltdem/core/exceptions.h>
#include <meltdem/flow/stokes_solver.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/table.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/matrix_free/operators.h>
#include <deal.II/matrix_free/tools.h>
#include <deal.II/multigrid/mg_coarse.h>
#include <deal.II/multigrid/mg_constrained_dofs.h>
#include <deal.II/multigrid/mg_matrix.h>
#include <deal.II/multigrid/mg_smoother.h>
#include <deal.II/multigrid/mg_transfer_matrix_free.h>
#include <deal.II/multigrid/multigrid.h>
#include <deal.II/numerics/vector_tools.h>

#include <set>
#include <tuple>


namespace MeltDEM::Flow
{
  namespace
  {
    template <typename Number>
    using Vector      = LinearAlgebra::distributed::Vector<Number>;
    using BlockVector = LinearAlgebra::distributed::BlockVector<double>;

    /// Quadrature point @p q of lane @p v of an FEEvaluation.
    template <int dim, typename FEEval>
    inline Point<dim>
    lane_point(const FEEval &phi, const unsigned int q, const unsigned int v)
    {
      Point<dim> x;
      for (int d = 0; d < dim; ++d)
        x[d] = phi.quadrature_point(q)[d][v];
      return x;
    }

    /// Bounding box of the quadrature points of lane @p v (for the obstacle
    /// lookup).
    template <int dim, typename FEEval>
    BoundingBox<dim>
    lane_box(const FEEval &phi, const unsigned int v)
    {
      Point<dim> lo = lane_point<dim>(phi, 0, v), hi = lo;
      for (unsigned int q = 1; q < phi.n_q_points; ++q)
        {
          const Point<dim> x = lane_point<dim>(phi, q, v);
          for (int d = 0; d < dim; ++d)
            {
              lo[d] = std::min(lo[d], x[d]);
              hi[d] = std::max(hi[d], x[d]);
            }
        }
      return BoundingBox<dim>({lo, hi});
    }

    /**
     * Coefficients at the quadrature points of every cell batch of a
     * MatrixFree object: density rho and viscosity mu (MaterialField),
     * reaction sigma = rho (chi / eta + r) (r: the time-derivative or
     * relaxation rate per unit density, 1/s) and (active mesh only) the
     * source: penalty source rho chi u_s / eta plus the field's force. The
     * obstacles are looked up once per cell.
     */
    template <int dim, typename Number>
    struct CellCoefficients
    {
      Table<2, VectorizedArray<Number>>                 rho, mu, sigma;
      Table<2, Tensor<1, dim, VectorizedArray<Number>>> source;
      /// The material field's force alone (empty without one).
      Table<2, Tensor<1, dim, VectorizedArray<Number>>> force;

      /// @p level_cells: @p mf is a multigrid level's (no source there).
      template <int degree>
      void
      fill(const MatrixFree<dim, Number> &mf,
           const unsigned int             dof_index,
           const StokesData              &data,
           const MaterialField<dim>      &material,
           const ObstacleSet<dim>        &obstacles,
           const bool                     level_cells,
           const double                   reaction)
      {
        FEEvaluation<dim, degree, degree + 1, dim, Number> phi(mf, dof_index);
        const unsigned int n_cells = mf.n_cell_batches(), n_q = phi.n_q_points;
        const bool         with_source = !level_cells;
        const bool         with_force  = with_source && material.has_force();
        rho.reinit(n_cells, n_q);
        mu.reinit(n_cells, n_q);
        sigma.reinit(n_cells, n_q);
        if (with_source)
          source.reinit(n_cells, n_q);
        force.reinit(with_force ? n_cells : 0, with_force ? n_q : 0);
        std::vector<unsigned int>   near;
        std::vector<Point<dim>>     x(n_q);
        std::vector<double>         density, viscosity;
        std::vector<Tensor<2, dim>> inverse_jacobian(n_q);
        std::vector<Tensor<1, dim>> field_force;
        for (unsigned int cell = 0; cell < n_cells; ++cell)
          {
            phi.reinit(cell);
            for (unsigned int v = 0;
                 v < mf.n_active_entries_per_cell_batch(cell);
                 ++v)
              {
                const auto dof_cell = mf.get_cell_iterator(cell, v, dof_index);
                const typename Triangulation<dim>::cell_iterator mesh_cell(
                  &dof_cell->get_triangulation(),
                  dof_cell->level(),
                  dof_cell->index());
                for (unsigned int q = 0; q < n_q; ++q)
                  x[q] = lane_point<dim>(phi, q, v);
                material.values(mesh_cell, level_cells, x, density, viscosity);
                if (with_force)
                  {
                    for (unsigned int q = 0; q < n_q; ++q)
                      {
                        const auto jinv = phi.inverse_jacobian(q);
                        for (int d = 0; d < dim; ++d)
                          for (int e = 0; e < dim; ++e)
                            inverse_jacobian[q][d][e] = jinv[d][e][v];
                      }
                    material.force(mesh_cell, x, inverse_jacobian, field_force);
                    for (unsigned int q = 0; q < n_q; ++q)
                      for (int d = 0; d < dim; ++d)
                        force(cell, q)[d][v] = field_force[q][d];
                  }
                obstacles.candidates(lane_box<dim>(phi, v), near);
                for (unsigned int q = 0; q < n_q; ++q)
                  {
                    Tensor<1, dim> us;
                    const double   chi =
                      near.empty() ? 0. : obstacles.mask(x[q], near, us);
                    const double s    = density[q] * chi / data.penalty;
                    rho(cell, q)[v]   = density[q];
                    mu(cell, q)[v]    = viscosity[q];
                    sigma(cell, q)[v] = s + density[q] * reaction;
                    if (with_source)
                      for (int d = 0; d < dim; ++d)
                        source(cell, q)[d][v] =
                          s * us[d] + (with_force ? field_force[q][d] : 0.);
                  }
              }
          }
      }
    };



    /**
     * Debug builds of deal.II check in integrate() that every point's data
     * was submitted; the raw point loop below writes the arrays directly, so
     * it sets those flags by one submission at point 0 whose entries it then
     * restores. Nothing happens in release builds.
     */
    template <int dim, typename FEEval>
    inline void
    mark_raw_submission(FEEval &phi)
    {
#ifdef DEBUG
      using VA = std::remove_reference_t<decltype(*phi.begin_values())>;
      const unsigned int nq = phi.n_q_points;
      VA *vals = phi.begin_values(), *grads = phi.begin_gradients();
      VA  saved_v[dim], saved_g[dim * dim];
      for (int c = 0; c < dim; ++c)
        saved_v[c] = vals[c * nq];
      for (int i = 0; i < dim * dim; ++i)
        saved_g[i] = grads[i * nq];
      phi.submit_value(typename FEEval::value_type(), 0);
      phi.submit_gradient(typename FEEval::gradient_type(), 0);
      for (int c = 0; c < dim; ++c)
        vals[c * nq] = saved_v[c];
      for (int i = 0; i < dim * dim; ++i)
        grads[i * nq] = saved_g[i];
#else
      (void)phi;
#endif
    }

    /**
     * The point loop of a vector-valued (dim components) cell integral on
     * FEEvaluation's raw arrays, for the geometry kind @p geometry (0:
     * Cartesian, diagonal inverse Jacobian J; 1: affine, J constant; 2:
     * general, J per point). At point q, kernel(q, v, g, value, flux) gets
     * the values v[c] and the physical gradients g[c][d] = du_c/dx_d and
     * returns the terms tested with the shape functions (value) and with
     * their gradients (flux); they are scaled by JxW and mapped back with
     * J^T in place, as submit_value() and submit_gradient() would do.
     *
     * Why not get_gradient()/submit_gradient(): with deal.II built without
     * SIMD (one lane) the tensors they return and take went through the
     * stack with mismatched load and store widths (store-forwarding stalls,
     * measured with perf): the point loop took twice the sum factorisation.
     */
    template <int geometry, int dim, typename FEEval, typename Kernel>
    DEAL_II_ALWAYS_INLINE inline void
    raw_point_loop(FEEval &phi, const Kernel &kernel)
    {
      using VA = std::remove_reference_t<decltype(*phi.begin_values())>;
      const unsigned int nq    = phi.n_q_points;
      VA *const          vals  = phi.begin_values();
      VA *const          grads = phi.begin_gradients();
      VA                 jac[dim][dim];
      const auto         load_jacobian = [&](const unsigned int q) {
        const auto j = phi.inverse_jacobian(q);
        for (int d = 0; d < dim; ++d)
          for (int e = 0; e < dim; ++e)
            jac[d][e] = j[d][e];
      };
      if (geometry < 2)
        load_jacobian(0);
      for (unsigned int q = 0; q < nq; ++q)
        {
          if (geometry == 2)
            load_jacobian(q);
          const VA jxw = phi.JxW(q);
          VA       v[dim], g[dim][dim], value[dim], flux[dim][dim];
          for (int c = 0; c < dim; ++c)
            {
              v[c] = vals[c * nq + q];
              for (int d = 0; d < dim; ++d)
                if (geometry == 0)
                  g[c][d] = jac[d][d] * grads[(c * dim + d) * nq + q];
                else
                  {
                    g[c][d] = jac[d][0] * grads[(c * dim) * nq + q];
                    for (int e = 1; e < dim; ++e)
                      g[c][d] += jac[d][e] * grads[(c * dim + e) * nq + q];
                  }
            }
          kernel(q, v, g, value, flux);
          for (int c = 0; c < dim; ++c)
            {
              vals[c * nq + q] = value[c] * jxw;
              for (int d = 0; d < dim; ++d)
                if (geometry == 0)
                  grads[(c * dim + d) * nq + q] =
                    flux[c][d] * (jac[d][d] * jxw);
                else
                  {
                    VA t = jac[0][d] * flux[c][0];
                    for (int e = 1; e < dim; ++e)
                      t += jac[e][d] * flux[c][e];
                    grads[(c * dim + d) * nq + q] = t * jxw;
                  }
            }
        }
    }

    /// raw_point_loop() with the geometry kind of @p phi's current cell.
    template <int dim, typename FEEval, typename Kernel>
    DEAL_II_ALWAYS_INLINE inline void
    for_each_point(FEEval &phi, const Kernel &kernel)
    {
      mark_raw_submission<dim>(phi);
      const auto type = phi.get_cell_type();
      if (type == internal::MatrixFreeFunctions::cartesian)
        raw_point_loop<0, dim>(phi, kernel);
      else if (type == internal::MatrixFreeFunctions::affine)
        raw_point_loop<1, dim>(phi, kernel);
      else
        raw_point_loop<2, dim>(phi, kernel);
    }

    /// Viscous flux at a point from the physical gradient g: 2 mu eps(u)
    /// (symmetric form, needed for variable viscosity; natural condition:
    /// zero traction) or mu grad u (Laplace form, constant viscosity; the
    /// classical do-nothing outflow (mu grad u - p I) n = 0).
    template <bool symmetric, int dim, typename VA>
    DEAL_II_ALWAYS_INLINE inline void
    point_viscous_flux(const VA mu,
                       const VA (&g)[dim][dim],
                       VA (&flux)[dim][dim])
    {
      for (int d = 0; d < dim; ++d)
        for (int e = 0; e < dim; ++e)
          flux[d][e] = symmetric ? mu * (g[d][e] + g[e][d]) : mu * g[d][e];
    }

    /// sigma u - div(viscous flux) on one cell: the velocity block A.
    template <bool symmetric, int dim, int degree, typename Number>
    inline void
    velocity_kernel(FEEvaluation<dim, degree, degree + 1, dim, Number> &phi,
                    const CellCoefficients<dim, Number>                &c,
                    const unsigned int                                  cell)
    {
      using VA           = VectorizedArray<Number>;
      const VA *const mu = &c.mu(cell, 0), *const sigma = &c.sigma(cell, 0);
      for_each_point<dim>(phi,
                          [&](const unsigned int q,
                              const VA(&v)[dim],
                              const VA(&g)[dim][dim],
                              VA(&value)[dim],
                              VA(&flux)[dim][dim]) {
                            point_viscous_flux<symmetric>(mu[q], g, flux);
                            for (int d = 0; d < dim; ++d)
                              value[d] = sigma[q] * v[d];
                          });
    }

    template <int dim, int degree, typename Number>
    inline void
    velocity_kernel(FEEvaluation<dim, degree, degree + 1, dim, Number> &phi,
                    const CellCoefficients<dim, Number>                &c,
                    const unsigned int                                  cell,
                    const bool symmetric)
    {
      if (symmetric)
        velocity_kernel<true>(phi, c, cell);
      else
        velocity_kernel<false>(phi, c, cell);
    }



    /**
     * The velocity block on a multigrid level (float): the operator that
     * the Chebyshev smoothers see.
     */
    template <int dim, int degree, typename Number>
    class VelocityOperator
      : public MatrixFreeOperators::Base<dim, Vector<Number>>
    {
    public:
      using FEEval = FEEvaluation<dim, degree, degree + 1, dim, Number>;

      void
      set_coefficients(const StokesData         &data,
                       const MaterialField<dim> &material,
                       const ObstacleSet<dim>   &obst,
                       const double              reaction)
      {
        symmetric = data.symmetric_gradient;
        coefficients.template fill<degree>(*this->data,
                                           0,
                                           data,
                                           material,
                                           obst,
                                           true,
                                           reaction);
      }

      void
      compute_diagonal() override
      {
        this->inverse_diagonal_entries =
          std::make_shared<DiagonalMatrix<Vector<Number>>>();
        Vector<Number> &diagonal = this->inverse_diagonal_entries->get_vector();
        this->data->initialize_dof_vector(diagonal);
        MatrixFreeTools::compute_diagonal(*this->data,
                                          diagonal,
                                          &VelocityOperator::local_cell,
                                          this);
        this->set_constrained_entries_to_one(diagonal);
        for (auto &d : diagonal)
          d = std::abs(d) > 0 ? Number(1) / d : Number(1);
      }

    private:
      void
      local_cell(FEEval &phi) const
      {
        phi.evaluate(EvaluationFlags::values | EvaluationFlags::gradients);
        velocity_kernel(phi,
                        coefficients,
                        phi.get_current_cell_index(),
                        symmetric);
        phi.integrate(EvaluationFlags::values | EvaluationFlags::gradients);
      }

      void
      apply_add(Vector<Number> &dst, const Vector<Number> &src) const override
      {
        const std::function<void(const MatrixFree<dim, Number> &,
                                 Vector<Number> &,
                                 const Vector<Number> &,
                                 const std::pair<unsigned int, unsigned int> &)>
          kernel = [&](const MatrixFree<dim, Number>               &mf,
                       Vector<Number>                              &out,
                       const Vector<Number>                        &in,
                       const std::pair<unsigned int, unsigned int> &range) {
            FEEval phi(mf);
            for (unsigned int cell = range.first; cell < range.second; ++cell)
              {
                phi.reinit(cell);
                phi.gather_evaluate(in,
                                    EvaluationFlags::values |
                                      EvaluationFlags::gradients);
                velocity_kernel(phi, coefficients, cell, symmetric);
                phi.integrate_scatter(EvaluationFlags::values |
                                        EvaluationFlags::gradients,
                                      out);
              }
          };
        this->data->cell_loop(kernel, dst, src);
      }

      CellCoefficients<dim, Number> coefficients;
      bool                          symmetric = false;
    };
  } // namespace



  template <int dim, int degree>
  class StokesSolver<dim, degree>::Implementation
  {
  public:
    static_assert(degree >= 2, "Taylor-Hood needs a velocity degree >= 2");
    using LevelOperator = VelocityOperator<dim, degree, float>;
    using UEval         = FEEvaluation<dim, degree, degree + 1, dim, double>;
    using PEval         = FEEvaluation<dim, degree - 1, degree + 1, 1, double>;
    using VA            = VectorizedArray<double>;
    static constexpr unsigned int u_constrained = 0, u_plain = 1, p_index = 2;
    /// A cell loop kernel from one vector to another (deal.II 9.4's
    /// cell_loop() needs the std::function).
    using VectorCellKernel =
      std::function<void(const MatrixFree<dim, double> &,
                         Vector<double> &,
                         const Vector<double> &,
                         const std::pair<unsigned int, unsigned int> &)>;

    Implementation(const parallel::distributed::Triangulation<dim> &mesh,
                   const StokesData                                &data)
      : mesh(mesh)
      , data(data)
      , mapping(degree)
      , fe_u(FE_Q<dim>(degree), dim)
      , fe_p(degree - 1)
      , dof_u(mesh)
      , dof_p(mesh)
      , material(std::make_shared<PointwiseMaterial<dim>>(
          [rho = data.density, mu = data.viscosity](const Point<dim> &) {
            return std::make_pair(rho, mu);
          }))
    {
    }

    const parallel::distributed::Triangulation<dim>             &mesh;
    StokesData                                                   data;
    MappingQ<dim>                                                mapping;
    FESystem<dim>                                                fe_u;
    FE_Q<dim>                                                    fe_p;
    DoFHandler<dim>                                              dof_u, dof_p;
    std::map<types::boundary_id, std::shared_ptr<Function<dim>>> dirichlet;
    /// rho and mu (default: StokesData's constants), perhaps a force.
    std::shared_ptr<MaterialField<dim>> material;
    std::set<types::boundary_id>        free_slip;
    /// Periodic pairs (lower id, upper id, direction).
    std::vector<std::tuple<types::boundary_id, types::boundary_id, int>>
                                   periodic;
    std::shared_ptr<Function<dim>> body_force;
    AffineConstraints<double>      constraints_u, plain_u, constraints_p;
    MatrixFree<dim, double>        mf;
    CellCoefficients<dim, double>  coefficients;
    ObstacleSet<dim>               obstacles;
    double                         h_min              = 0;
    bool                           pressure_nullspace = false;

    MGConstrainedDoFs                                      mg_constrained;
    MGLevelObject<std::shared_ptr<MatrixFree<dim, float>>> mg_data;
    MGLevelObject<LevelOperator>                           mg_operators;
    std::unique_ptr<MGTransferMatrixFree<dim, float>>      mg_transfer;
    Vector<double> pressure_mass_inverse;
    /// -div(c grad p), c = 1 / (sigma + sigma_0), and its AMG.
    TrilinosWrappers::SparseMatrix    pressure_laplace;
    TrilinosWrappers::PreconditionAMG pressure_amg;
    bool                              use_penalty_schur = false;

    BlockVector solution, lifting;
    /// Rate r [1/s] of the reaction rho r: c0 / dt (BDF) or the pseudo-time
    /// relaxation of the Newton steps (0: none).
    double reaction = 0;
    /// update_material() was called: the coefficients are rebuilt once, by
    /// the next solve (together with a new reaction rate).
    bool material_changed = false;
    using QField          = Table<2, Tensor<1, dim, VectorizedArray<double>>>;
    /// The advecting velocity at the quadrature points (Newton iterate u_k or
    /// time extrapolation).
    QField advection;
    bool   with_advection = false;
    /// grad u_k at the quadrature points: the Newton term rho (du . grad) u_k
    /// of the linearised convection (steady solves).
    Table<2, Tensor<2, dim, VectorizedArray<double>>> advection_gradient;
    bool                                              with_newton = false;
    /// Momentum source of the earlier states per density: r u_k +
    /// (u_k . grad) u_k (Newton) or (c1 u^n - c2 u^{n-1}) / dt (BDF).
    QField history;
    bool   with_history = false;

    /// Time stepping: t, the state before the last step and its step size.
    double      current_time = 0, last_dt = 0;
    BlockVector old_solution;
    bool        have_old = false;

    /**
     * The state kept over a mesh change (ghosted, all relevant DoFs): the
     * velocity, the previous step's velocity (BDF2) and the pressure, one
     * SolutionTransfer each (measured with deal.II 9.4: one transfer of two
     * vectors at once returned wrong values on two ranks after refinement).
     */
    using Transfer =
      parallel::distributed::SolutionTransfer<dim, Vector<double>>;
    struct KeptField
    {
      Vector<double>            values;
      std::unique_ptr<Transfer> transfer;
    };
    std::vector<KeptField> kept; // u, p (, u_old)

    /// @p v in a layout with every locally relevant DoF of @p dof ghosted.
    static Vector<double>
    relevant_copy(const Vector<double> &v, const DoFHandler<dim> &dof)
    {
      IndexSet relevant;
      DoFTools::extract_locally_relevant_dofs(dof, relevant);
      Vector<double> w(dof.locally_owned_dofs(),
                       relevant,
                       dof.get_triangulation().get_communicator());
      w.copy_locally_owned_data_from(v);
      w.update_ghost_values();
      return w;
    }

    void
    prepare_mesh_change()
    {
      kept.clear();
      kept.resize(have_old ? 3 : 2);
      kept[0].values = relevant_copy(solution.block(0), dof_u);
      kept[1].values = relevant_copy(solution.block(1), dof_p);
      if (have_old)
        kept[2].values = relevant_copy(old_solution.block(0), dof_u);
      for (unsigned int i = 0; i < kept.size(); ++i)
        {
          kept[i].transfer = std::make_unique<Transfer>(i == 1 ? dof_p : dof_u);
          kept[i].transfer->prepare_for_coarsening_and_refinement(
            kept[i].values);
        }
    }

    void
    finish_mesh_change()
    {
      AssertThrow(!kept.empty(),
                  ExcMessage("finish_mesh_change() without "
                             "prepare_mesh_change()"));
      setup(); // DoFs, constraints, multigrid, obstacle coefficients
      const MPI_Comm comm = mesh.get_communicator();
      // interpolate() writes the ghost DoFs of owned cells too: the targets
      // need every locally relevant DoF; hanging nodes (and periodic
      // partners) then follow from the transferred values
      const auto restore = [&](KeptField                       &field,
                               const DoFHandler<dim>           &dof,
                               const AffineConstraints<double> &c,
                               Vector<double>                  &dst) {
        IndexSet relevant;
        DoFTools::extract_locally_relevant_dofs(dof, relevant);
        Vector<double> out(dof.locally_owned_dofs(), relevant, comm);
        field.transfer->interpolate(out);
        dst.copy_locally_owned_data_from(out);
        c.distribute(dst);
      };
      restore(kept[0], dof_u, plain_u, solution.block(0));
      restore(kept[1], dof_p, constraints_p, solution.block(1));
      solution.update_ghost_values();
      if (have_old)
        {
          initialize(old_solution);
          restore(kept[2], dof_u, plain_u, old_solution.block(0));
          old_solution.update_ghost_values();
        }
      kept.clear();
    }

    /**
     * @p v (laid out for u_constrained) copied into the layout of u_plain,
     * ghosted. FEEvaluation indexes a vector's ghosts by the layout of its
     * own DoF index; the two differ when periodic partners on other ranks
     * are needed by one view only (a periodic DoF on a Dirichlet face).
     */
    Vector<double>
    plain_copy(const Vector<double> &v) const
    {
      Vector<double> w;
      mf.initialize_dof_vector(w, u_plain);
      w.copy_locally_owned_data_from(v);
      w.update_ghost_values();
      return w;
    }

    /// field = a u + b w at the quadrature points.
    void
    evaluate_velocity(QField               &field,
                      const double          a,
                      const Vector<double> &u,
                      const double          b = 0,
                      const Vector<double> *w = nullptr) const
    {
      // u_plain: the constrained index would read the Dirichlet values as 0
      UEval                eu(mf, u_plain), ew(mf, u_plain);
      const Vector<double> up = plain_copy(u);
      const Vector<double> wp = w ? plain_copy(*w) : Vector<double>();
      field.reinit(mf.n_cell_batches(), eu.n_q_points);
      for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
        {
          eu.reinit(cell);
          eu.gather_evaluate(up, EvaluationFlags::values);
          if (w)
            {
              ew.reinit(cell);
              ew.gather_evaluate(wp, EvaluationFlags::values);
            }
          for (unsigned int q = 0; q < eu.n_q_points; ++q)
            {
              field(cell, q) = a * eu.get_value(q);
              if (w)
                field(cell, q) += b * ew.get_value(q);
            }
        }
    }

    void
    set_advection_from_solution()
    {
      evaluate_velocity(advection, 1., solution.block(0));
      with_advection = true;
    }

    /**
     * The Newton linearisation at the current state u_k: advection by u_k,
     * the term rho (du . grad) u_k in the operator, and
     * history = r u_k + (u_k . grad) u_k (the right-hand side's share of
     * rho (u . grad) u, and of the relaxation rho r (u - u_k)).
     */
    void
    set_newton_linearisation(const double relaxation)
    {
      UEval                eu(mf, u_plain);
      const Vector<double> up = plain_copy(solution.block(0));
      advection.reinit(mf.n_cell_batches(), eu.n_q_points);
      history.reinit(mf.n_cell_batches(), eu.n_q_points);
      advection_gradient.reinit(mf.n_cell_batches(), eu.n_q_points);
      for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
        {
          eu.reinit(cell);
          eu.gather_evaluate(up,
                             EvaluationFlags::values |
                               EvaluationFlags::gradients);
          for (unsigned int q = 0; q < eu.n_q_points; ++q)
            {
              const auto value            = eu.get_value(q);
              const auto grad             = eu.get_gradient(q);
              advection(cell, q)          = value;
              advection_gradient(cell, q) = grad;
              history(cell, q)            = relaxation * value + grad * value;
            }
        }
      with_advection = true;
      with_newton    = true;
      with_history   = true;
    }

    /// Set the relaxation or time-derivative rate r (c0 / dt; the reaction
    /// is rho r).
    void
    set_reaction(const double value)
    {
      if (value != reaction || material_changed)
        {
          reaction = value;
          set_obstacles(obstacles.states());
        }
    }

    SolverInfo
    advance(const double dt)
    {
      check_input(dt > 0 && std::isfinite(dt),
                  "time step",
                  to_string(dt),
                  "a finite time step > 0");
      // BDF2 with variable step (w = dt / dt_old), BDF1 for the first step
      const double w     = have_old ? dt / last_dt : 0.;
      const double c0    = have_old ? (1. + 2. * w) / (1. + w) : 1.;
      const double c1    = have_old ? 1. + w : 1.;
      const double c2    = have_old ? w * w / (1. + w) : 0.;
      const double t_new = current_time + dt;
      for (auto &bc : dirichlet)
        bc.second->set_time(t_new);
      if (body_force)
        body_force->set_time(t_new);

      solution.update_ghost_values();
      if (have_old)
        {
          old_solution.update_ghost_values();
          // u* = (1 + w) u^n - w u^{n-1}
          evaluate_velocity(advection,
                            1. + w,
                            solution.block(0),
                            -w,
                            &old_solution.block(0));
          evaluate_velocity(history,
                            c1 / dt,
                            solution.block(0),
                            -c2 / dt,
                            &old_solution.block(0));
        }
      else
        {
          evaluate_velocity(advection, 1., solution.block(0));
          evaluate_velocity(history, 1. / dt, solution.block(0));
        }
      with_advection = true;
      with_history   = true;
      set_reaction(c0 / dt);

      BlockVector      previous(solution);
      const SolverInfo info = solve(&previous);
      old_solution.reinit(previous);
      old_solution = previous;
      have_old     = true;
      last_dt      = dt;
      current_time = t_new;
      return info;
    }

    /// max |u| over the quadrature points.
    double
    max_velocity() const
    {
      UEval                u(mf, u_plain);
      double               m        = 0;
      const Vector<double> velocity = plain_copy(solution.block(0));
      for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
        {
          u.reinit(cell);
          u.gather_evaluate(velocity, EvaluationFlags::values);
          for (unsigned int q = 0; q < u.n_q_points; ++q)
            {
              const auto v = u.get_value(q).norm();
              for (unsigned int l = 0;
                   l < mf.n_active_entries_per_cell_batch(cell);
                   ++l)
                m = std::max(m, v[l]);
            }
        }
      return Utilities::MPI::max(m, mesh.get_communicator());
    }

    FlowStatistics
    statistics() const
    {
      UEval                u(mf, u_plain);
      double               energy = 0, divergence = 0, max_u = 0;
      const Vector<double> velocity = plain_copy(solution.block(0));
      for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
        {
          u.reinit(cell);
          u.gather_evaluate(velocity,
                            EvaluationFlags::values |
                              EvaluationFlags::gradients);
          for (unsigned int q = 0; q < u.n_q_points; ++q)
            {
              const auto u2 = u.get_value(q).norm_square();
              const auto e  = coefficients.rho(cell, q) * u2 * u.JxW(q);
              const auto d  = u.get_divergence(q);
              const auto g  = d * d * u.JxW(q);
              for (unsigned int l = 0;
                   l < mf.n_active_entries_per_cell_batch(cell);
                   ++l)
                {
                  energy += e[l];
                  divergence += g[l];
                  max_u = std::max(max_u, u2[l]);
                }
            }
        }
      const MPI_Comm comm = mesh.get_communicator();
      FlowStatistics s;
      s.time           = current_time;
      s.kinetic_energy = 0.5 * Utilities::MPI::sum(energy, comm);
      s.divergence_l2  = std::sqrt(Utilities::MPI::sum(divergence, comm));
      s.max_velocity   = std::sqrt(Utilities::MPI::max(max_u, comm));
      return s;
    }

    void
    set_initial_velocity(const Function<dim> &u0, const double t0)
    {
      solution.block(0) = 0;
      VectorTools::interpolate(mapping, dof_u, u0, solution.block(0));
      plain_u.distribute(solution.block(0));
      solution.block(1) = 0;
      solution.update_ghost_values();
      current_time = t0;
      have_old     = false;
    }

    /**
     * Steady Navier-Stokes by Newton's method from the Stokes solution,
     * damped by a constant pseudo-time relaxation rho r (u - u_k), r = c
     * max|u_Stokes| / L (c: StokesData::newton_relaxation, L: the domain's
     * extent): it keeps the Stokes multigrid and the Schur approximation
     * good preconditioners (the convection rho U k of the smooth modes,
     * which they do not see, is outweighed by rho r) and leaves the steady
     * state unchanged. Measured on Schaefer-Turek 2D-1 (Q3, 432 cells):
     * c = 4 converges in 31 steps of 16 FGMRES iterations, pure Newton
     * (c -> 0) in 7 steps of 550. The linear solves are inexact (residual
     * reduced by StokesData::newton_linear_reduction). Converged when the
     * nonlinear residual at u_k (the step's initial residual) fell below
     * @p tolerance times that of the Stokes solution, or the velocity change
     * below @p tolerance ||u|| (a linear problem).
     */
    SolverInfo
    solve_navier_stokes(const unsigned int max_steps, const double tolerance)
    {
      with_advection = false;
      with_history   = false;
      with_newton    = false;
      reaction       = 0;
      // the Stokes start only needs the accuracy of a Newton step
      SolverInfo   info   = solve(nullptr, data.newton_linear_reduction);
      const double extent = std::pow(GridTools::volume(mesh), 1. / dim);
      const double r =
        data.newton_relaxation * solution.block(0).linfty_norm() / extent;
      double     first_residual = 0;
      const auto finish         = [&]() {
        // the converged state: advection by itself, no relaxation (residual
        // forces then see the steady Navier-Stokes operator)
        with_newton  = false;
        with_history = false;
        set_advection_from_solution();
        set_reaction(0);
      };
      for (unsigned int k = 0; k < max_steps; ++k)
        {
          set_newton_linearisation(r);
          set_reaction(r);
          const BlockVector previous = solution;
          const SolverInfo  step =
            solve(&previous, data.newton_linear_reduction);
          info.iterations += step.iterations;
          info.residual = step.residual;
          if (k == 0)
            first_residual = step.initial_residual;
          else if (step.initial_residual <= tolerance * first_residual)
            {
              // u_k was converged (the step made it only better)
              finish();
              return info;
            }
          ++info.nonlinear_steps;
          Vector<double> change = solution.block(0);
          change -= previous.block(0);
          if (change.l2_norm() <= tolerance * solution.block(0).l2_norm())
            {
              finish();
              return info;
            }
        }
      finish();
      throw SimulationError(
        "Newton's method for steady Navier-Stokes did not converge in " +
        std::to_string(max_steps) +
        " steps: the Reynolds number may be too high for a steady state "
        "(run the time-dependent solver instead), or raise "
        "'Flow/newton relaxation'.");
    }

    double
    pressure_at(const Point<dim> &x) const
    {
      double value = 0, found = 0;
      try
        {
          const auto cell_and_point =
            GridTools::find_active_cell_around_point(mapping, dof_p, x);
          // on a distributed mesh the search may end in an artificial
          // region and return no cell
          if (cell_and_point.first.state() == IteratorState::valid &&
              cell_and_point.first->is_locally_owned())
            {
              const Quadrature<dim> q(
                GeometryInfo<dim>::project_to_unit_cell(cell_and_point.second));
              FEValues<dim> fe_values(mapping, fe_p, q, update_values);
              fe_values.reinit(cell_and_point.first);
              std::vector<double> v(1);
              fe_values.get_function_values(solution.block(1), v);
              value = v[0];
              found = 1;
            }
        }
      catch (...)
        {
        }
      found = Utilities::MPI::sum(found, mesh.get_communicator());
      check_input(found > 0,
                  "pressure point",
                  "(" + to_string(x[0]) + ", ...) is not inside the mesh",
                  "a point inside the domain");
      return Utilities::MPI::sum(value, mesh.get_communicator()) / found;
    }

    void
    initialize(BlockVector &v) const
    {
      v.reinit(2);
      mf.initialize_dof_vector(v.block(0), u_constrained);
      mf.initialize_dof_vector(v.block(1), p_index);
      v.collect_sizes();
    }

    // ---------------------------------------------------------- setup
    /// Boundary ids of the mesh (all ranks).
    std::set<types::boundary_id>
    mesh_boundary_ids() const
    {
      std::set<types::boundary_id> ids;
      for (const auto &cell : mesh.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto f : cell->face_indices())
            if (cell->at_boundary(f))
              ids.insert(cell->face(f)->boundary_id());
      const auto all = Utilities::MPI::compute_set_union(
        std::vector<types::boundary_id>(ids.begin(), ids.end()),
        mesh.get_communicator());
      return {all.begin(), all.end()};
    }

    /// The do-nothing (outflow) boundaries: those without a condition.
    std::set<types::boundary_id>
    outflow_ids() const
    {
      std::set<types::boundary_id> outflow;
      for (const auto id : mesh_boundary_ids())
        {
          bool has_condition = dirichlet.count(id) || free_slip.count(id);
          for (const auto &[a, b, d] : periodic)
            has_condition |= id == a || id == b;
          if (!has_condition)
            outflow.insert(id);
        }
      return outflow;
    }

    void
    make_periodicity_constraints(const DoFHandler<dim>     &dof,
                                 AffineConstraints<double> &c) const
    {
      for (const auto &[a, b, d] : periodic)
        DoFTools::make_periodicity_constraints(dof, a, b, d, c);
    }

    /**
     * Periodicity on multigrid level @p level: the DoFs of every face with
     * the upper id of a pair equal those of its periodic neighbour of the
     * same level. Built here rather than taken from MGConstrainedDoFs
     * (deal.II 9.4), which orients each pair by the order in which a rank
     * meets its cells: ranks then disagree, and with hanging nodes at a
     * periodic face the multigrid V-cycle stops converging on two ranks.
     * Rows already constrained (boundary values) are left alone; chains
     * over two directions are resolved by close().
     */
    void
    add_level_periodicity_constraints(const unsigned int         level,
                                      AffineConstraints<double> &c) const
    {
      if (periodic.empty())
        return;
      const unsigned int                   n = fe_u.n_dofs_per_face();
      std::vector<types::global_dof_index> slave(n), master(n);
      for (const auto &cell : dof_u.cell_iterators_on_level(level))
        if (cell->level_subdomain_id() != numbers::artificial_subdomain_id)
          for (const auto f : cell->face_indices())
            if (cell->has_periodic_neighbor(f) &&
                cell->periodic_neighbor(f)->level() == cell->level() &&
                cell->periodic_neighbor(f)->level_subdomain_id() !=
                  numbers::artificial_subdomain_id)
              {
                const auto id       = cell->face(f)->boundary_id();
                bool       is_upper = false;
                for (const auto &[a, b, d] : periodic)
                  is_upper |= id == b;
                if (!is_upper)
                  continue;
                cell->face(f)->get_mg_dof_indices(level, slave, 0);
                cell->periodic_neighbor(f)
                  ->face(cell->periodic_neighbor_face_no(f))
                  ->get_mg_dof_indices(level, master, 0);
                for (unsigned int i = 0; i < n; ++i)
                  if (c.can_store_line(slave[i]) &&
                      !c.is_constrained(slave[i]) && slave[i] != master[i])
                    {
                      c.add_line(slave[i]);
                      c.add_entry(slave[i], master[i], 1.);
                    }
              }
    }

    /**
     * Every condition names a boundary of the mesh, none names one twice,
     * free-slip boundaries are plane and normal to a coordinate axis (what
     * the multigrid levels can constrain), periodic pairs are periodic
     * faces of the mesh. Throws InputError.
     */
    void
    check_boundary_conditions() const
    {
      const auto  ids = mesh_boundary_ids();
      std::string known;
      for (const auto id : ids)
        known += (known.empty() ? "" : ", ") + std::to_string(id);
      std::map<types::boundary_id, unsigned int> uses;
      for (const auto &bc : dirichlet)
        ++uses[bc.first];
      for (const auto id : free_slip)
        ++uses[id];
      for (const auto &[a, b, d] : periodic)
        {
          ++uses[a];
          ++uses[b];
          check_input(d >= 0 && d < dim,
                      "periodic direction",
                      std::to_string(d),
                      "0 ... " + std::to_string(dim - 1));
        }
      for (const auto &[id, n] : uses)
        {
          check_input(ids.count(id) == 1,
                      "boundary id",
                      std::to_string(id),
                      "a boundary id of the mesh (" + known + ")");
          check_input(n == 1,
                      "boundary id",
                      std::to_string(id) + " has " + std::to_string(n) +
                        " conditions",
                      "one condition (velocity, free slip or periodic) "
                      "per boundary");
        }
      // plane, axis-normal free-slip faces; periodic faces matched
      std::map<types::boundary_id, int> normal_axis;
      bool curved = false, unmatched = false, hanging = false;
      for (const auto &cell : mesh.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto f : cell->face_indices())
            if (cell->at_boundary(f))
              {
                const auto id = cell->face(f)->boundary_id();
                for (const auto &[a, b, d] : periodic)
                  if (id == a || id == b)
                    {
                      if (!cell->has_periodic_neighbor(f))
                        unmatched = true;
                      else if (cell->periodic_neighbor_is_coarser(f) ||
                               cell->periodic_neighbor(f)->has_children())
                        hanging = true;
                    }
                if (free_slip.count(id) == 0)
                  continue;
                // the face's vertices share one coordinate
                int axis = -1;
                for (int d = 0; d < dim && axis < 0; ++d)
                  {
                    bool same = true;
                    for (const auto v : cell->face(f)->vertex_indices())
                      same &= std::abs(cell->face(f)->vertex(v)[d] -
                                       cell->face(f)->vertex(0)[d]) <
                              1e-10 * cell->diameter();
                    if (same)
                      axis = d;
                  }
                const auto known_axis = normal_axis.find(id);
                if (axis < 0 ||
                    cell->face(f)->manifold_id() != numbers::flat_manifold_id ||
                    (known_axis != normal_axis.end() &&
                     known_axis->second != axis))
                  curved = true;
                normal_axis[id] = axis;
              }
      const MPI_Comm comm = mesh.get_communicator();
      check_input(Utilities::MPI::max(int(curved), comm) == 0,
                  "free-slip boundary",
                  "a boundary that is curved or not normal to one coordinate "
                  "axis",
                  "plane boundaries normal to x, y or z (one id per plane)");
      check_input(Utilities::MPI::max(int(unmatched), comm) == 0,
                  "periodic boundary pair",
                  "faces without a periodic neighbour",
                  "a pair the mesh was made periodic for "
                  "(Triangulation::add_periodicity) before refinement");
      // deal.II 9.4's multigrid mishandles refinement edges on periodic
      // faces (measured: iterations double on one rank, no convergence on
      // two); keep the refinement alike on both sides
      check_input(Utilities::MPI::max(int(hanging), comm) == 0,
                  "periodic boundary pair",
                  "cells of different refinement levels meet across it",
                  "the same refinement on both sides of a periodic boundary "
                  "(move local refinement, e.g. around obstacles, away from "
                  "periodic faces)");
    }

    void
    setup()
    {
      check_input(degree == data.velocity_degree,
                  "parameter 'Flow/velocity degree'",
                  std::to_string(data.velocity_degree),
                  "the degree this solver is built for, " +
                    std::to_string(degree));
      material->reinit(QGauss<dim>(degree + 1));
      dof_u.distribute_dofs(fe_u);
      dof_u.distribute_mg_dofs();
      dof_p.distribute_dofs(fe_p);
      h_min = GridTools::minimal_cell_diameter(mesh) / std::sqrt(double(dim));

      IndexSet relevant_u, relevant_p;
      DoFTools::extract_locally_relevant_dofs(dof_u, relevant_u);
      DoFTools::extract_locally_relevant_dofs(dof_p, relevant_p);
      check_boundary_conditions();
      // reading without boundary values: hanging nodes and periodicity
      plain_u.reinit(relevant_u);
      DoFTools::make_hanging_node_constraints(dof_u, plain_u);
      make_periodicity_constraints(dof_u, plain_u);
      // order matters where conditions meet (corners, edges): each call
      // leaves DoFs constrained by an earlier one alone
      constraints_u.reinit(relevant_u);
      DoFTools::make_hanging_node_constraints(dof_u, constraints_u);
      make_periodicity_constraints(dof_u, constraints_u);
      for (const auto &bc : dirichlet)
        VectorTools::interpolate_boundary_values(mapping,
                                                 dof_u,
                                                 bc.first,
                                                 Functions::ZeroFunction<dim>(
                                                   dim),
                                                 constraints_u);
      if (!free_slip.empty())
        VectorTools::compute_no_normal_flux_constraints(dof_u,
                                                        0,
                                                        free_slip,
                                                        constraints_u,
                                                        mapping);
      constraints_p.reinit(relevant_p);
      DoFTools::make_hanging_node_constraints(dof_p, constraints_p);
      make_periodicity_constraints(dof_p, constraints_p);
      if (!periodic.empty())
        {
          // a periodic partner may lie on another rank: every rank must see
          // the same lines for the DoFs it shares
          const MPI_Comm comm = mesh.get_communicator();
          constraints_u.make_consistent_in_parallel(dof_u.locally_owned_dofs(),
                                                    relevant_u,
                                                    comm);
          constraints_p.make_consistent_in_parallel(dof_p.locally_owned_dofs(),
                                                    relevant_p,
                                                    comm);
          plain_u.make_consistent_in_parallel(dof_u.locally_owned_dofs(),
                                              relevant_u,
                                              comm);
        }
      plain_u.close();
      constraints_u.close();
      constraints_p.close();

      // a pressure constant is free unless some boundary is an outflow
      pressure_nullspace = outflow_ids().empty();

      typename MatrixFree<dim, double>::AdditionalData ad;
      ad.tasks_parallel_scheme = MatrixFree<dim, double>::AdditionalData::none;
      ad.mapping_update_flags  = update_values | update_gradients |
                                update_JxW_values | update_quadrature_points;
      mf.reinit(mapping,
                std::vector<const DoFHandler<dim> *>{&dof_u, &dof_u, &dof_p},
                std::vector<const AffineConstraints<double> *>{&constraints_u,
                                                               &plain_u,
                                                               &constraints_p},
                std::vector<QGauss<1>>{QGauss<1>(degree + 1)},
                ad);

      // multigrid hierarchy for the velocity block
      const unsigned int n_levels = mesh.n_global_levels();
      mg_constrained.clear();
      mg_constrained.initialize(dof_u);
      std::set<types::boundary_id> dirichlet_ids;
      for (const auto &bc : dirichlet)
        dirichlet_ids.insert(bc.first);
      mg_constrained.make_zero_boundary_constraints(dof_u, dirichlet_ids);
      for (const auto id : free_slip)
        mg_constrained.make_no_normal_flux_constraints(dof_u, id, 0);
      mg_data.resize(0, n_levels - 1);
      velocity_mg.reset();
      mg_operators.resize(0, n_levels - 1);
      for (unsigned int level = 0; level < n_levels; ++level)
        {
          IndexSet relevant;
          DoFTools::extract_locally_relevant_level_dofs(dof_u, level, relevant);
          AffineConstraints<double> level_constraints;
          level_constraints.reinit(relevant);
          level_constraints.add_lines(
            mg_constrained.get_boundary_indices(level));
          add_level_periodicity_constraints(level, level_constraints);
          level_constraints.close();
          typename MatrixFree<dim, float>::AdditionalData lad;
          lad.tasks_parallel_scheme =
            MatrixFree<dim, float>::AdditionalData::none;
          lad.mapping_update_flags = update_values | update_gradients |
                                     update_JxW_values |
                                     update_quadrature_points;
          lad.mg_level   = level;
          mg_data[level] = std::make_shared<MatrixFree<dim, float>>();
          mg_data[level]->reinit(mapping,
                                 dof_u,
                                 level_constraints,
                                 QGauss<1>(degree + 1),
                                 lad);
          mg_operators[level].initialize(mg_data[level], mg_constrained, level);
        }
      mg_transfer =
        std::make_unique<MGTransferMatrixFree<dim, float>>(mg_constrained);
      mg_transfer->build(dof_u);

      initialize(solution);
      initialize(lifting);
      set_obstacles(obstacles.states());
    }

    void
    set_obstacles(const std::vector<ObstacleState<dim>> &states)
    {
      for (const auto &o : states)
        check_input(o.radius > 0 && std::isfinite(o.radius),
                    "obstacle radius",
                    to_string(o.radius),
                    "a finite radius > 0");
      obstacles.reinit(states, data.mask_width * h_min);
      if (dof_u.n_dofs() == 0)
        return;
      coefficients.template fill<degree>(mf,
                                         u_constrained,
                                         data,
                                         *material,
                                         obstacles,
                                         false,
                                         reaction);
      for (unsigned int level = mg_operators.min_level();
           level <= mg_operators.max_level();
           ++level)
        {
          mg_operators[level].set_coefficients(data,
                                               *material,
                                               obstacles,
                                               reaction);
          mg_operators[level].compute_diagonal();
        }
      velocity_mg.reset(); // the level operators changed
      compute_pressure_mass();
      material_changed  = false;
      use_penalty_schur = !states.empty() || reaction > 0;
      if (use_penalty_schur)
        assemble_pressure_laplace();
    }

    /// Diagonal of the pressure mass weighted by 1/mu (after the
    /// coefficients): the Schur complement preconditioner
    /// S^-1 ~ -M_(1/mu)^-1 (Silvester-Wathen, variable mu).
    void
    compute_pressure_mass()
    {
      mf.initialize_dof_vector(pressure_mass_inverse, p_index);
      const std::function<void(PEval &)> mass = [this](PEval &p) {
        p.evaluate(EvaluationFlags::values);
        const unsigned int cell = p.get_current_cell_index();
        for (unsigned int q = 0; q < p.n_q_points; ++q)
          {
            VectorizedArray<double> inverse_mu = 1.;
            for (unsigned int v = 0; v < VectorizedArray<double>::size(); ++v)
              if (coefficients.mu(cell, q)[v] > 0)
                inverse_mu[v] = 1. / coefficients.mu(cell, q)[v];
            p.submit_value(inverse_mu * p.get_value(q), q);
          }
        p.integrate(EvaluationFlags::values);
      };
      MatrixFreeTools::compute_diagonal(mf,
                                        pressure_mass_inverse,
                                        mass,
                                        p_index);
      for (auto &m : pressure_mass_inverse)
        m = m > 0 ? 1. / m : 0.;
    }

    /**
     * Where the penalty dominates, A ~ sigma M and the Schur complement
     * B A^{-1} B^T ~ -div(sigma^{-1} grad): the Cahouet-Chabard idea with a
     * variable reaction. S^{-1} ~ -(mu M_p^{-1} + L_c^{-1}) with
     * L_c = -div(c grad), c = 1/(sigma + sigma_0), sigma_0 = mu / L^2 for
     * the domain size L (its part vanishes where no obstacle is), Dirichlet
     * p = 0 on outflow boundaries; L_c^{-1} is one AMG V-cycle.
     */
    void
    assemble_pressure_laplace()
    {
      const double extent  = std::pow(GridTools::volume(mesh), 1. / dim);
      const double sigma_0 = data.viscosity / (extent * extent);
      AffineConstraints<double> c;
      {
        IndexSet relevant;
        DoFTools::extract_locally_relevant_dofs(dof_p, relevant);
        c.reinit(relevant);
        DoFTools::make_hanging_node_constraints(dof_p, c);
        make_periodicity_constraints(dof_p, c);
        for (const auto id : outflow_ids())
          VectorTools::interpolate_boundary_values(
            mapping,
            dof_p,
            id,
            Functions::ZeroFunction<dim>(),
            c);
        c.close();
      }
      TrilinosWrappers::SparsityPattern sp(dof_p.locally_owned_dofs(),
                                           mesh.get_communicator());
      DoFTools::make_sparsity_pattern(dof_p, sp, c, false);
      sp.compress();
      pressure_laplace.reinit(sp);
      const QGauss<dim>                    quadrature(degree + 1);
      FEValues<dim>                        fe_values(mapping,
                              fe_p,
                              quadrature,
                              update_gradients | update_JxW_values |
                                update_quadrature_points);
      const unsigned int                   n = fe_p.n_dofs_per_cell();
      FullMatrix<double>                   cell_matrix(n, n);
      std::vector<types::global_dof_index> indices(n);
      std::vector<unsigned int>            near;
      std::vector<double>                  density, viscosity;
      for (const auto &cell : dof_p.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            cell_matrix = 0;
            material->values(cell,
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
            c.distribute_local_to_global(cell_matrix,
                                         indices,
                                         pressure_laplace);
          }
      pressure_laplace.compress(VectorOperation::add);
      TrilinosWrappers::PreconditionAMG::AdditionalData amg;
      amg.elliptic              = true;
      amg.higher_order_elements = degree > 2;
      amg.smoother_sweeps       = 2;
      amg.aggregation_threshold = 0.02;
      pressure_amg.initialize(pressure_laplace, amg);
    }

    // ---------------------------------------------------------- operators
    /**
     * dst = [A B^T; B 0] src on the velocity space @p u_index (constrained:
     * the system; plain: the residual of every velocity DoF).
     */
    void
    apply_system(BlockVector       &dst,
                 const BlockVector &src,
                 const unsigned int u_index) const
    {
      const std::function<void(const MatrixFree<dim, double> &,
                               BlockVector &,
                               const BlockVector &,
                               const std::pair<unsigned int, unsigned int> &)>
        kernel = [&](const MatrixFree<dim, double>               &m,
                     BlockVector                                 &out,
                     const BlockVector                           &in,
                     const std::pair<unsigned int, unsigned int> &range) {
          UEval u(m, u_index);
          PEval p(m, p_index);
          for (unsigned int cell = range.first; cell < range.second; ++cell)
            {
              u.reinit(cell);
              p.reinit(cell);
              u.gather_evaluate(in.block(0),
                                EvaluationFlags::values |
                                  EvaluationFlags::gradients);
              p.gather_evaluate(in.block(1), EvaluationFlags::values);
              momentum_points(u,
                              cell,
                              [&](const unsigned int q,
                                  const VA(&g)[dim][dim],
                                  VA(&)[dim],
                                  VA(&flux)[dim][dim]) {
                                VA div = g[0][0];
                                for (int d = 1; d < dim; ++d)
                                  div += g[d][d];
                                const VA pressure = p.get_value(q);
                                for (int d = 0; d < dim; ++d)
                                  flux[d][d] -= pressure;
                                p.submit_value(-div, q);
                              });
              u.integrate_scatter(EvaluationFlags::values |
                                    EvaluationFlags::gradients,
                                  out.block(0));
              p.integrate_scatter(EvaluationFlags::values, out.block(1));
            }
        };
      mf.cell_loop(kernel, dst, src, true);
    }

    /// The momentum terms at every point of the evaluated @p u on @p cell,
    /// then extra(q, g, value, flux) (g: the physical velocity gradient;
    /// e.g. the pressure coupling), submitted in place.
    template <typename Extra>
    DEAL_II_ALWAYS_INLINE inline void
    momentum_points(UEval &u, const unsigned int cell, const Extra &extra) const
    {
      with_viscous_form([&](auto form) {
        constexpr bool symmetric = decltype(form)::value;
        for_each_point<dim>(
          u,
          [&](const unsigned int q,
              const VA(&v)[dim],
              const VA(&g)[dim][dim],
              VA(&value)[dim],
              VA(&flux)[dim][dim]) {
            momentum_terms<symmetric>(cell, q, v, g, value, flux);
            extra(q, g, value, flux);
          });
      });
    }

    /// Calls f(std::true_type()) for the symmetric viscous form 2 mu eps(u),
    /// f(std::false_type()) for the Laplace form mu grad u.
    template <typename F>
    void
    with_viscous_form(const F &f) const
    {
      if (data.symmetric_gradient)
        f(std::true_type());
      else
        f(std::false_type());
    }

    /**
     * The momentum terms at point q of @p cell from the values v and the
     * physical gradients g: the viscous flux and
     * sigma u + rho ((a . grad) u + (u . grad) u_k) (the advection and
     * Newton terms when set).
     */
    template <bool symmetric>
    DEAL_II_ALWAYS_INLINE inline void
    momentum_terms(const unsigned int cell,
                   const unsigned int q,
                   const VA (&v)[dim],
                   const VA (&g)[dim][dim],
                   VA (&value)[dim],
                   VA (&flux)[dim][dim]) const
    {
      point_viscous_flux<symmetric>(coefficients.mu(cell, q), g, flux);
      const VA sigma = coefficients.sigma(cell, q);
      for (int d = 0; d < dim; ++d)
        value[d] = sigma * v[d];
      if (with_advection || with_newton)
        {
          const VA rho = coefficients.rho(cell, q);
          // value += rho m x (m: dim x dim, x: dim; arrays or tensors)
          const auto add_product = [&](const auto &m, const auto &x) {
            for (int d = 0; d < dim; ++d)
              {
                VA c = m[d][0] * x[0];
                for (int e = 1; e < dim; ++e)
                  c += m[d][e] * x[e];
                value[d] += rho * c;
              }
          };
          if (with_advection)
            add_product(g, advection(cell, q));
          if (with_newton)
            add_product(advection_gradient(cell, q), v);
        }
    }

    /// dst = A u: the momentum (velocity) block alone, constrained space.
    void
    apply_momentum(Vector<double> &dst, const Vector<double> &src) const
    {
      const VectorCellKernel kernel =
        [&](const MatrixFree<dim, double>               &m,
            Vector<double>                              &out,
            const Vector<double>                        &in,
            const std::pair<unsigned int, unsigned int> &range) {
          UEval u(m, u_constrained);
          for (unsigned int cell = range.first; cell < range.second; ++cell)
            {
              u.reinit(cell);
              u.gather_evaluate(in,
                                EvaluationFlags::values |
                                  EvaluationFlags::gradients);
              momentum_points(u, cell, [](auto &&...) {});
              u.integrate_scatter(EvaluationFlags::values |
                                    EvaluationFlags::gradients,
                                  out);
            }
        };
      mf.cell_loop(kernel, dst, src, true);
    }

    /// dst = B^T p (velocity space, constrained).
    void
    apply_gradient(Vector<double> &dst, const Vector<double> &p_src) const
    {
      const VectorCellKernel kernel =
        [&](const MatrixFree<dim, double>               &m,
            Vector<double>                              &out,
            const Vector<double>                        &in,
            const std::pair<unsigned int, unsigned int> &range) {
          UEval u(m, u_constrained);
          PEval p(m, p_index);
          for (unsigned int cell = range.first; cell < range.second; ++cell)
            {
              u.reinit(cell);
              p.reinit(cell);
              p.gather_evaluate(in, EvaluationFlags::values);
              for (unsigned int q = 0; q < u.n_q_points; ++q)
                {
                  SymmetricTensor<2, dim, VectorizedArray<double>> s;
                  for (int d = 0; d < dim; ++d)
                    s[d][d] = -p.get_value(q);
                  u.submit_symmetric_gradient(s, q);
                }
              u.integrate_scatter(EvaluationFlags::gradients, out);
            }
        };
      mf.cell_loop(kernel, dst, p_src, true);
    }

    /// Body force plus penalty source rho chi u_s / eta at a quadrature point.
    Tensor<1, dim, VectorizedArray<double>>
    load(const UEval &u, const unsigned int cell, const unsigned int q) const
    {
      Tensor<1, dim, VectorizedArray<double>> f = coefficients.source(cell, q);
      if (body_force)
        {
          // one vector_value() per point (a field function looks the point
          // up once, not once per component)
          dealii::Vector<double> value(dim);
          for (unsigned int v = 0; v < mf.n_active_entries_per_cell_batch(cell);
               ++v)
            {
              body_force->vector_value(lane_point<dim>(u, q, v), value);
              for (int d = 0; d < dim; ++d)
                f[d][v] += value[d];
            }
        }
      return f;
    }

    /// Load vector: body force, penalty source and the earlier states'
    /// momentum (time stepping, relaxation), on velocity space u_index.
    void
    assemble_load(Vector<double> &dst, const unsigned int u_index) const
    {
      mf.initialize_dof_vector(dst, u_index);
      UEval u(mf, u_index);
      for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
        {
          u.reinit(cell);
          for (unsigned int q = 0; q < u.n_q_points; ++q)
            {
              auto f = load(u, cell, q);
              if (with_history)
                f += coefficients.rho(cell, q) * history(cell, q);
              u.submit_value(f, q);
            }
          u.integrate_scatter(EvaluationFlags::values, dst);
        }
      dst.compress(VectorOperation::add);
    }

    /**
     * Right-hand side of the homogeneous problem for u_0 = u - u_D:
     * velocity rows f + penalty source - a(u_D, v), pressure rows
     * int q div u_D, with u_D the lifting of the Dirichlet values (read
     * without constraints, so the values on constrained DoFs count).
     */
    void
    assemble_rhs(BlockVector &rhs, BlockVector &lift) const
    {
      lift.update_ghost_values();
      UEval u(mf, u_constrained);
      PEval p(mf, p_index);
      for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
        {
          u.reinit(cell);
          p.reinit(cell);
          u.read_dof_values_plain(lift.block(0));
          u.evaluate(EvaluationFlags::values | EvaluationFlags::gradients);
          // the operator's own momentum terms of u_D, negated
          momentum_points(u,
                          cell,
                          [&](const unsigned int q,
                              const VA(&g)[dim][dim],
                              VA(&value)[dim],
                              VA(&flux)[dim][dim]) {
                            auto f = load(u, cell, q);
                            if (with_history)
                              f += coefficients.rho(cell, q) * history(cell, q);
                            for (int d = 0; d < dim; ++d)
                              {
                                value[d] = f[d] - value[d];
                                for (int e = 0; e < dim; ++e)
                                  flux[d][e] = -flux[d][e];
                              }
                            VA div = g[0][0];
                            for (int d = 1; d < dim; ++d)
                              div += g[d][d];
                            p.submit_value(div, q);
                          });
          u.integrate_scatter(EvaluationFlags::values |
                                EvaluationFlags::gradients,
                              rhs.block(0));
          p.integrate_scatter(EvaluationFlags::values, rhs.block(1));
        }
      rhs.compress(VectorOperation::add);
      lift.zero_out_ghost_values();
    }

    // ---------------------------------------------------------- solve
    using SmootherType = PreconditionChebyshev<LevelOperator, Vector<float>>;
    using VelocityPreconditioner =
      PreconditionMG<dim, Vector<float>, MGTransferMatrixFree<dim, float>>;
    /**
     * The velocity block's V-cycle, kept while the level operators stay the
     * same (set_obstacles() drops it): the Chebyshev smoothers estimate
     * their eigenvalues once, not in every solve (the coarse level's
     * estimate runs up to as many CG iterations as the level has DoFs).
     */
    struct VelocityMultigrid
    {
      mg::SmootherRelaxation<SmootherType, Vector<float>> smoother;
      MGCoarseGridApplySmoother<Vector<float>>            coarse;
      mg::Matrix<Vector<float>>                           matrix;
      MGLevelObject<MatrixFreeOperators::MGInterfaceOperator<LevelOperator>>
                                                interface_operators;
      mg::Matrix<Vector<float>>                 interface;
      std::unique_ptr<Multigrid<Vector<float>>> multigrid;
      std::unique_ptr<VelocityPreconditioner>   preconditioner;
    };
    std::unique_ptr<VelocityMultigrid> velocity_mg;

    const VelocityPreconditioner &
    velocity_multigrid()
    {
      if (velocity_mg)
        return *velocity_mg->preconditioner;
      velocity_mg = std::make_unique<VelocityMultigrid>();
      VelocityMultigrid                                   &v = *velocity_mg;
      MGLevelObject<typename SmootherType::AdditionalData> smoother_data(
        mg_operators.min_level(),
        mg_operators.max_level());
      for (unsigned int level = mg_operators.min_level();
           level <= mg_operators.max_level();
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
              smoother_data[0].eig_cg_n_iterations = mg_operators[0].m();
            }
          smoother_data[level].preconditioner =
            mg_operators[level].get_matrix_diagonal_inverse();
        }
      v.smoother.initialize(mg_operators, smoother_data);
      v.coarse.initialize(v.smoother);
      v.matrix.initialize(mg_operators);
      v.interface_operators.resize(mg_operators.min_level(),
                                   mg_operators.max_level());
      for (unsigned int level = mg_operators.min_level();
           level <= mg_operators.max_level();
           ++level)
        v.interface_operators[level].initialize(mg_operators[level]);
      v.interface.initialize(v.interface_operators);
      v.multigrid = std::make_unique<Multigrid<Vector<float>>>(v.matrix,
                                                               v.coarse,
                                                               *mg_transfer,
                                                               v.smoother,
                                                               v.smoother);
      v.multigrid->set_edge_matrices(v.interface, v.interface);
      v.preconditioner = std::make_unique<VelocityPreconditioner>(dof_u,
                                                                  *v.multigrid,
                                                                  *mg_transfer);
      return *v.preconditioner;
    }

    /**
     * One linear solve; @p guess (the previous state) starts FGMRES, which
     * stops at data.tolerance ||rhs|| or, if @p reduction > 0, once the
     * residual fell by that factor from its start (inexact Newton).
     */
    SolverInfo
    solve(const BlockVector *guess = nullptr, const double reduction = 0)
    {
      if (material_changed)
        set_obstacles(obstacles.states());
      // lifting of the Dirichlet values (with hanging nodes)
      AffineConstraints<double> values;
      {
        IndexSet relevant;
        DoFTools::extract_locally_relevant_dofs(dof_u, relevant);
        values.reinit(relevant);
        DoFTools::make_hanging_node_constraints(dof_u, values);
        for (const auto &bc : dirichlet)
          VectorTools::interpolate_boundary_values(mapping,
                                                   dof_u,
                                                   bc.first,
                                                   *bc.second,
                                                   values);
        values.close();
      }
      BlockVector lift;
      initialize(lift);
      values.distribute(lift.block(0));
      BlockVector rhs;
      initialize(rhs);
      assemble_rhs(rhs, lift);
      if (pressure_nullspace)
        remove_constant(rhs.block(1)); // consistent up to round-off

      const auto &velocity_preconditioner = velocity_multigrid();

      struct SystemMatrix
      {
        const Implementation *self;
        void
        vmult(BlockVector &dst, const BlockVector &src) const
        {
          self->apply_system(dst, src, u_constrained);
          // constrained rows: identity
          for (const auto &i : self->constraints_u.get_lines())
            if (dst.block(0).locally_owned_elements().is_element(i.index))
              dst.block(0)[i.index] = src.block(0)[i.index];
        }
      } system{this};

      struct BlockPreconditioner
      {
        const Implementation                                   *self;
        const PreconditionMG<dim,
                             Vector<float>,
                             MGTransferMatrixFree<dim, float>> *velocity;
        mutable Vector<double>                                  tmp, ptmp;
        void
        vmult(BlockVector &dst, const BlockVector &src) const
        {
          // p = S^{-1} r_p with S ~ -M_p / mu
          dst.block(1) = src.block(1);
          dst.block(1).scale(self->pressure_mass_inverse);
          dst.block(1) *= -1.; // the mass is weighted by 1/mu

          // ... - L_c^{-1} r_p where the penalty dominates
          if (self->use_penalty_schur)
            {
              if (ptmp.size() == 0)
                ptmp.reinit(src.block(1));
              self->pressure_amg.vmult(ptmp, src.block(1));
              dst.block(1).add(-1., ptmp);
            }

          if (self->pressure_nullspace)
            self->remove_constant(dst.block(1));
          // u = A^{-1} (r_u - B^T p)
          if (tmp.size() == 0)
            tmp.reinit(src.block(0));
          self->apply_gradient(tmp, dst.block(1));
          self->constraints_u.set_zero(tmp);
          tmp.sadd(-1., 1., src.block(0));
          velocity->vmult(dst.block(0), tmp);

          self->constraints_u.set_zero(dst.block(0));
        }
      } preconditioner{this, &velocity_preconditioner, {}, {}};

      BlockVector x;
      initialize(x);
      if (guess)
        {
          // u_0 = u - u_D, zero on the constrained rows
          x.block(0) = guess->block(0);
          x.block(0) -= lift.block(0);
          constraints_u.set_zero(x.block(0));
          x.block(1) = guess->block(1);
        }
      ReductionControl control(data.max_iterations,
                               data.tolerance * rhs.l2_norm(),
                               reduction,
                               false,
                               false);
      typename SolverFGMRES<BlockVector>::AdditionalData gmres_data;
      gmres_data.max_basis_size = 100;
      SolverFGMRES<BlockVector> gmres(control, gmres_data);
      SolverInfo                info;
      try
        {
          if (rhs.l2_norm() > 0)
            gmres.solve(system, x, rhs, preconditioner);
          else
            x = 0;
        }
      catch (const SolverControl::NoConvergence &e)
        {
          throw SimulationError(
            "the Stokes solver did not converge in " +
            std::to_string(e.last_step) + " iterations (residual " +
            to_string(e.last_residual / rhs.l2_norm()) +
            " relative). Raise 'Flow/max iterations', or a penalty "
            "'Flow/penalty' far below the mesh's diffusion time makes the "
            "system ill-conditioned: raise it.");
        }
      info.iterations       = control.last_step();
      info.initial_residual = rhs.l2_norm() > 0 ? control.initial_value() : 0.;
      info.residual =
        rhs.l2_norm() > 0 ? control.last_value() / rhs.l2_norm() : 0.;

      // u = u_0 + u_D: hanging nodes of u_0 from its free values, then the
      // lifting (Dirichlet values and its own hanging nodes)
      solution.reinit(x);
      solution = x;
      constraints_u.distribute(solution.block(0));
      solution.block(0) += lift.block(0);
      constraints_p.distribute(solution.block(1));
      if (pressure_nullspace)
        remove_mean_pressure(solution.block(1));
      solution.update_ghost_values();
      return info;
    }

    void
    remove_constant(Vector<double> &p) const
    {
      p.add(-p.mean_value());
    }

    /// Subtract the integral mean of the pressure.
    void
    remove_mean_pressure(Vector<double> &p) const
    {
      p.update_ghost_values();
      PEval  phi(mf, p_index);
      double integral = 0, volume = 0;
      for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
        {
          phi.reinit(cell);
          phi.gather_evaluate(p, EvaluationFlags::values);
          for (unsigned int q = 0; q < phi.n_q_points; ++q)
            for (unsigned int v = 0;
                 v < mf.n_active_entries_per_cell_batch(cell);
                 ++v)
              {
                integral += phi.get_value(q)[v] * phi.JxW(q)[v];
                volume += phi.JxW(q)[v];
              }
        }
      integral = Utilities::MPI::sum(integral, mesh.get_communicator());
      volume   = Utilities::MPI::sum(volume, mesh.get_communicator());
      p.zero_out_ghost_values();
      p.add(-integral / volume);
    }

    // ---------------------------------------------------------- loads
    std::vector<HydrodynamicLoad<dim>>
    obstacle_loads() const
    {
      const auto                        &states = obstacles.states();
      std::vector<HydrodynamicLoad<dim>> loads(states.size());
      if (states.empty())
        return loads;
      UEval                     u(mf, u_plain);
      std::vector<unsigned int> near;
      const Vector<double>      velocity = plain_copy(solution.block(0));
      dealii::Vector<double>    body_value(dim);
      std::vector<HydrodynamicLoad<dim>> displaced(states.size());
      std::vector<double>                indicator_volume(states.size());
      for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
        {
          u.reinit(cell);
          u.gather_evaluate(velocity, EvaluationFlags::values);
          for (unsigned int v = 0; v < mf.n_active_entries_per_cell_batch(cell);
               ++v)
            {
              obstacles.candidates(lane_box<dim>(u, v), near);
              for (const unsigned int i : near)
                for (unsigned int q = 0; q < u.n_q_points; ++q)
                  {
                    const Point<dim> x   = lane_point<dim>(u, q, v);
                    const double     chi = obstacles.indicator(i, x);
                    if (chi == 0)
                      continue;
                    Tensor<1, dim> uq, body;
                    for (int d = 0; d < dim; ++d)
                      uq[d] = u.get_value(q)[d][v];
                    // the body force on the fluid the obstacle displaces
                    // (buoyancy; surface tension where it crosses an
                    // interface), which the pressure there balances
                    if (coefficients.force.size(0) > 0)
                      for (int d = 0; d < dim; ++d)
                        body[d] = coefficients.force(cell, q)[d][v];
                    if (body_force)
                      {
                        body_force->vector_value(x, body_value);
                        for (int d = 0; d < dim; ++d)
                          body[d] += body_value[d];
                      }
                    const Tensor<1, dim> f =
                      coefficients.rho(cell, q)[v] * chi / data.penalty *
                      (uq - states[i].velocity_at(x)) * u.JxW(q)[v];
                    const Tensor<1, dim> b = chi * body * u.JxW(q)[v];
                    loads[i].force += f;
                    displaced[i].force -= b;
                    indicator_volume[i] += chi * u.JxW(q)[v];
                    const Tensor<1, dim> r = x - states[i].centre;
                    if constexpr (dim == 2)
                      {
                        loads[i].torque[0] += r[0] * f[1] - r[1] * f[0];
                        displaced[i].torque[0] -= r[0] * b[1] - r[1] * b[0];
                      }
                    else
                      {
                        loads[i].torque += cross_product_3d(r, f);
                        displaced[i].torque -= cross_product_3d(r, b);
                      }
                  }
            }
        }
      // the displaced fluid's body force: its chi-weighted mean times the
      // obstacle's volume (the indicator's band lies inside the sphere, so
      // int chi is the volume of radius R - w/2)
      const MPI_Comm comm = mesh.get_communicator();
      for (unsigned int i = 0; i < loads.size(); ++i)
        {
          const double v_chi = Utilities::MPI::sum(indicator_volume[i], comm);
          const double r     = states[i].radius;
          const double volume =
            dim == 2 ? numbers::PI * r * r : 4. / 3. * numbers::PI * r * r * r;
          const double scale = v_chi > 0 ? volume / v_chi : 0.;
          loads[i].force =
            Utilities::MPI::sum(loads[i].force, comm) +
            scale * Utilities::MPI::sum(displaced[i].force, comm);
          loads[i].torque =
            Utilities::MPI::sum(loads[i].torque, comm) +
            scale * Utilities::MPI::sum(displaced[i].torque, comm);
        }
      return loads;
    }

    Tensor<1, dim>
    boundary_force(const types::boundary_id id) const
    {
      // residual of every velocity DoF at the solution
      BlockVector s(2), r(2);
      mf.initialize_dof_vector(s.block(0), u_plain);
      mf.initialize_dof_vector(s.block(1), p_index);
      s.collect_sizes();
      r.reinit(s);
      s.block(0).copy_locally_owned_data_from(solution.block(0));
      s.block(1).copy_locally_owned_data_from(solution.block(1));
      apply_system(r, s, u_plain);
      Vector<double> load;
      assemble_load(load, u_plain);
      r.block(0) -= load;

      // the boundary's DoFs, by component
      const std::vector<IndexSet> on_boundary = [&] {
        std::vector<IndexSet> sets;
        for (int d = 0; d < dim; ++d)
          {
            ComponentMask mask(dim, false);
            mask.set(d, true);
            sets.push_back(DoFTools::extract_boundary_dofs(dof_u, mask, {id}));
          }
        return sets;
      }();
      Tensor<1, dim> force;
      for (int d = 0; d < dim; ++d)
        for (const auto i : on_boundary[d])
          if (r.block(0).locally_owned_elements().is_element(i))
            force[d] -= r.block(0)[i];
      return Utilities::MPI::sum(force, mesh.get_communicator());
    }
  };



  template <int dim, int degree>
  StokesSolver<dim, degree>::StokesSolver(
    const parallel::distributed::Triangulation<dim> &mesh,
    const StokesData                                &data)
    : impl(std::make_unique<Implementation>(mesh, data))
  {
  }

  template <int dim, int degree>
  StokesSolver<dim, degree>::~StokesSolver() = default;

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::set_dirichlet(
    const types::boundary_id              id,
    const std::shared_ptr<Function<dim>> &velocity)
  {
    impl->dirichlet[id] = velocity;
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::set_material(const MaterialFunction<dim> &material)
  {
    impl->material = std::make_shared<PointwiseMaterial<dim>>(material);
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::set_material_field(
    const std::shared_ptr<MaterialField<dim>> &field)
  {
    Assert(field, ExcInternalError());
    impl->material = field;
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::update_material()
  {
    impl->material->reinit(QGauss<dim>(degree + 1));
    impl->material_changed = true;
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::set_free_slip(const types::boundary_id id)
  {
    impl->free_slip.insert(id);
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::set_periodic(const types::boundary_id lower,
                                          const types::boundary_id upper,
                                          const unsigned int       direction)
  {
    impl->periodic.emplace_back(lower, upper, int(direction));
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::prepare_mesh_change()
  {
    impl->prepare_mesh_change();
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::finish_mesh_change()
  {
    impl->finish_mesh_change();
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::set_body_force(
    const std::shared_ptr<Function<dim>> &force)
  {
    impl->body_force = force;
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::setup()
  {
    impl->setup();
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::set_obstacles(
    const std::vector<ObstacleState<dim>> &states)
  {
    impl->set_obstacles(states);
  }

  template <int dim, int degree>
  SolverInfo
  StokesSolver<dim, degree>::solve()
  {
    return impl->solve();
  }

  template <int dim, int degree>
  SolverInfo
  StokesSolver<dim, degree>::solve_navier_stokes(const unsigned int max_steps,
                                                 const double       tolerance)
  {
    return impl->solve_navier_stokes(max_steps, tolerance);
  }

  template <int dim, int degree>
  SolverInfo
  StokesSolver<dim, degree>::advance(const double dt)
  {
    return impl->advance(dt);
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::set_initial_velocity(const Function<dim> &u0,
                                                  const double         t0)
  {
    impl->set_initial_velocity(u0, t0);
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::initialize_vector(
    LinearAlgebra::distributed::BlockVector<double> &v) const
  {
    impl->initialize(v);
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::vmult(
    LinearAlgebra::distributed::BlockVector<double>       &dst,
    const LinearAlgebra::distributed::BlockVector<double> &src) const
  {
    impl->apply_system(dst, src, Implementation::u_constrained);
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::vmult_momentum(
    LinearAlgebra::distributed::Vector<double>       &dst,
    const LinearAlgebra::distributed::Vector<double> &src) const
  {
    impl->apply_momentum(dst, src);
  }

  template <int dim, int degree>
  void
  StokesSolver<dim, degree>::vmult_pressure_gradient(
    LinearAlgebra::distributed::Vector<double>       &dst,
    const LinearAlgebra::distributed::Vector<double> &src) const
  {
    impl->apply_gradient(dst, src);
  }

  template <int dim, int degree>
  double
  StokesSolver<dim, degree>::time() const
  {
    return impl->current_time;
  }

  template <int dim, int degree>
  double
  StokesSolver<dim, degree>::courant_time_step(const double courant) const
  {
    const double u = impl->max_velocity();
    return u > 0 ? courant * impl->h_min / (degree * u) :
                   std::numeric_limits<double>::infinity();
  }

  template <int dim, int degree>
  FlowStatistics
  StokesSolver<dim, degree>::statistics() const
  {
    return impl->statistics();
  }

  template <int dim, int degree>
  const ObstacleSet<dim> &
  StokesSolver<dim, degree>::obstacle_set() const
  {
    return impl->obstacles;
  }

  template <int dim, int degree>
  double
  StokesSolver<dim, degree>::pressure_at(const Point<dim> &x) const
  {
    return impl->pressure_at(x);
  }

  template <int dim, int degree>
  std::vector<HydrodynamicLoad<dim>>
  StokesSolver<dim, degree>::obstacle_loads() const
  {
    return impl->obstacle_loads();
  }

  template <int dim, int degree>
  Tensor<1, dim>
  StokesSolver<dim, degree>::boundary_force(const types::boundary_id id) const
  {
    return impl->boundary_force(id);
  }

  template <int dim, int degree>
  const DoFHandler<dim> &
  StokesSolver<dim, degree>::velocity_dof_handler() const
  {
    return impl->dof_u;
  }

  template <int dim, int degree>
  const DoFHandler<dim> &
  StokesSolver<dim, degree>::pressure_dof_handler() const
  {
    return impl->dof_p;
  }

  template <int dim, int degree>
  const LinearAlgebra::distributed::BlockVector<double> &
  StokesSolver<dim, degree>::solution() const
  {
    return impl->solution;
  }

  template <int dim, int degree>
  const Mapping<dim> &
  StokesSolver<dim, degree>::mapping() const
  {
    return impl->mapping;
  }

  template <int dim, int degree>
  double
  StokesSolver<dim, degree>::cell_size() const
  {
    return impl->h_min;
  }



  template class StokesSolver<2, 2>;
  template class StokesSolver<2, 3>;
  template class StokesSolver<3, 2>;
  template class StokesSolver<3, 3>;
} // namespace MeltDEM::Flow
