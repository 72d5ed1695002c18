#include <meltdem/flow/navier_stokes_solver.h>

#include "navier_stokes_implementation.h"

namespace MeltDEM::Flow
{



  template <int dim, int degree>
  FlowTimeHistory
  NavierStokesSolver<dim, degree>::time_history() const
  {
    return {impl->history.time, impl->history.last_dt, impl->history.have_old};
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::prepare_serialization()
  {
    impl->refuse_during_step("prepare_serialization()");
    auto                                          &d    = impl->discretization;
    std::vector<const DoFHandler<dim> *>           dofs = {&d.dof_u, &d.dof_p};
    std::vector<const DistributedVector<double> *> vectors =
      {&impl->solution.block(0), &impl->solution.block(1)};
    if (impl->history.have_old)
      {
        dofs.push_back(&d.dof_u);
        vectors.push_back(&impl->history.old_solution.block(0));
      }
    impl->serialization.prepare_serialization(dofs, vectors);
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::setup_from_serialization(
    const FlowTimeHistory &history)
  {
    impl->transfer.clear();
    impl->serialization.clear();
    impl->set_up_discretization();
    auto                                    &d    = impl->discretization;
    std::vector<const DoFHandler<dim> *>     dofs = {&d.dof_u, &d.dof_p};
    std::vector<DistributedVector<double> *> targets =
      {&impl->solution.block(0), &impl->solution.block(1)};
    impl->history.time     = history.time;
    impl->history.last_dt  = history.last_dt;
    impl->history.have_old = history.have_old;
    if (history.have_old)
      {
        d.initialize(impl->history.old_solution);
        dofs.push_back(&d.dof_u);
        targets.push_back(&impl->history.old_solution.block(0));
      }
    FlowMeshTransfer<dim>::deserialize(dofs, targets);
    impl->solution.update_ghost_values();
    if (history.have_old)
      impl->history.old_solution.update_ghost_values();
  }



  template <int dim, int degree>
  NavierStokesSolver<dim, degree>::NavierStokesSolver(
    const parallel::distributed::Triangulation<dim> &mesh,
    const NavierStokesData                          &data)
    : impl(std::make_unique<Implementation>(mesh, data))
  {
  }

  template <int dim, int degree>
  NavierStokesSolver<dim, degree>::~NavierStokesSolver() = default;

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::set_dirichlet(
    const types::boundary_id              id,
    const std::shared_ptr<Function<dim>> &velocity)
  {
    impl->refuse_after_setup("set_dirichlet()");
    impl->boundary.dirichlet[id] = velocity;
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::set_material(
    const MaterialFunction<dim> &material)
  {
    impl->refuse_after_setup("set_material()");
    impl->material = std::make_shared<PointwiseMaterial<dim>>(material);
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::set_material_field(
    const std::shared_ptr<MaterialField<dim>> &field)
  {
    Assert(field, ExcInternalError());
    impl->material = field;
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::update_material()
  {
    impl->refresh_material();
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::set_free_slip(const types::boundary_id id)
  {
    impl->refuse_after_setup("set_free_slip()");
    impl->boundary.free_slip.insert(id);
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::set_periodic(const types::boundary_id lower,
                                                const types::boundary_id upper,
                                                const unsigned int direction)
  {
    impl->refuse_after_setup("set_periodic()");
    impl->boundary.periodic.emplace_back(lower, upper, int(direction));
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::set_body_force(
    const std::shared_ptr<Function<dim>> &force)
  {
    impl->refuse_after_setup("set_body_force()");
    impl->body_force = force;
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::setup()
  {
    impl->setup();
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::set_obstacles(
    const std::vector<RigidBodyState<dim>> &states)
  {
    impl->set_obstacles(states);
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::set_solids(
    const std::vector<const SolidRegion<dim> *> &solids)
  {
    impl->obstacles.set_solids(solids);
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::set_gap_relief(
    const double                                              cells,
    const std::vector<typename ObstacleSet<dim>::ReliefWall> &walls)
  {
    impl->relief_cells = cells;
    impl->obstacles.set_relief_walls(walls);
  }

  template <int dim, int degree>
  SolverInfo
  NavierStokesSolver<dim, degree>::solve()
  {
    return impl->solve_steady(MomentumLinearization<dim>(), 0., nullptr, 0.);
  }

  template <int dim, int degree>
  SolverInfo
  NavierStokesSolver<dim, degree>::solve_navier_stokes(
    const unsigned int max_steps,
    const double       tolerance)
  {
    return impl->solve_navier_stokes(max_steps, tolerance);
  }

  template <int dim, int degree>
  SolverInfo
  NavierStokesSolver<dim, degree>::advance(const double dt)
  {
    impl->prepare_step(dt);
    const SolverInfo info = impl->solve_step();
    impl->commit_step();
    return info;
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::prepare_step(const double dt)
  {
    impl->prepare_step(dt);
  }

  template <int dim, int degree>
  SolverInfo
  NavierStokesSolver<dim, degree>::solve_step()
  {
    return impl->solve_step();
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::commit_step()
  {
    impl->commit_step();
  }

  template <int dim, int degree>
  bool
  NavierStokesSolver<dim, degree>::step_in_progress() const
  {
    return impl->step.active;
  }

  template <int dim, int degree>
  const LinearAlgebra::distributed::BlockVector<double> &
  NavierStokesSolver<dim, degree>::trial_solution() const
  {
    if (!impl->step.active || impl->step.solves == 0)
      throw std::logic_error(
        "NavierStokesSolver::trial_solution() without solve_step()");
    return impl->step.trial;
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::set_initial_velocity(const Function<dim> &u0,
                                                        const double         t0)
  {
    impl->set_initial_velocity(u0, t0);
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::prepare_mesh_change()
  {
    impl->prepare_mesh_change();
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::finish_mesh_change()
  {
    impl->finish_mesh_change();
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::initialize_vector(
    LinearAlgebra::distributed::BlockVector<double> &v) const
  {
    impl->discretization.initialize(v);
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::vmult(
    LinearAlgebra::distributed::BlockVector<double>       &dst,
    const LinearAlgebra::distributed::BlockVector<double> &src) const
  {
    impl->make_operator(impl->equation, impl->equation_reaction)
      .apply_system(dst, src, FlowDiscretization<dim, degree>::u_constrained);
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::vmult_momentum(
    LinearAlgebra::distributed::Vector<double>       &dst,
    const LinearAlgebra::distributed::Vector<double> &src) const
  {
    impl->make_operator(impl->equation, impl->equation_reaction)
      .apply_momentum(dst, src);
  }

  template <int dim, int degree>
  void
  NavierStokesSolver<dim, degree>::vmult_pressure_gradient(
    LinearAlgebra::distributed::Vector<double>       &dst,
    const LinearAlgebra::distributed::Vector<double> &src) const
  {
    SaddlePointOperator<dim, degree>::apply_gradient(impl->discretization,
                                                     dst,
                                                     src);
  }

  template <int dim, int degree>
  double
  NavierStokesSolver<dim, degree>::time() const
  {
    return impl->history.time;
  }

  template <int dim, int degree>
  double
  NavierStokesSolver<dim, degree>::courant_time_step(const double courant) const
  {
    const double u = Postprocessors::max_velocity(impl->discretization,
                                                  impl->solution.block(0));
    return u > 0 ? courant * impl->discretization.h_min / (degree * u) :
                   std::numeric_limits<double>::infinity();
  }

  template <int dim, int degree>
  double
  NavierStokesSolver<dim, degree>::penalty_time() const
  {
    return impl->data.penalty;
  }

  template <int dim, int degree>
  FlowStatistics
  NavierStokesSolver<dim, degree>::statistics() const
  {
    return Postprocessors::statistics(impl->discretization,
                                      impl->current_coefficients(),
                                      impl->solution.block(0),
                                      impl->history.time);
  }

  template <int dim, int degree>
  const ObstacleSet<dim> &
  NavierStokesSolver<dim, degree>::obstacle_set() const
  {
    return impl->obstacles;
  }

  template <int dim, int degree>
  double
  NavierStokesSolver<dim, degree>::pressure_at(const Point<dim> &x) const
  {
    return Postprocessors::pressure_at(impl->discretization,
                                       impl->solution.block(1),
                                       x);
  }

  template <int dim, int degree>
  std::vector<PartialLoad<dim>>
  NavierStokesSolver<dim, degree>::obstacle_partial_loads(
    const LinearAlgebra::distributed::BlockVector<double> *state) const
  {
    const LoadIntegrator<dim, degree> integrator(impl->discretization,
                                                 impl->current_coefficients(),
                                                 impl->obstacles,
                                                 impl->data.penalty,
                                                 impl->body_force.get());
    return integrator.partial_loads(state ? state->block(0) :
                                            impl->solution.block(0));
  }

  template <int dim, int degree>
  std::vector<RigidBodyLoad<dim>>
  NavierStokesSolver<dim, degree>::obstacle_loads() const
  {
    return complete_on_all_ranks(obstacle_partial_loads(),
                                 impl->discretization.mesh.get_communicator());
  }

  template <int dim, int degree>
  Tensor<1, dim>
  NavierStokesSolver<dim, degree>::boundary_force(
    const types::boundary_id id) const
  {
    return Postprocessors::boundary_force(
      impl->discretization,
      impl->make_operator(impl->equation, impl->equation_reaction),
      impl->solution,
      id);
  }

  template <int dim, int degree>
  const DoFHandler<dim> &
  NavierStokesSolver<dim, degree>::velocity_dof_handler() const
  {
    return impl->discretization.dof_u;
  }

  template <int dim, int degree>
  const DoFHandler<dim> &
  NavierStokesSolver<dim, degree>::pressure_dof_handler() const
  {
    return impl->discretization.dof_p;
  }

  template <int dim, int degree>
  const LinearAlgebra::distributed::BlockVector<double> &
  NavierStokesSolver<dim, degree>::solution() const
  {
    return impl->solution;
  }

  template <int dim, int degree>
  const LinearAlgebra::distributed::BlockVector<double> &
  NavierStokesSolver<dim, degree>::previous_solution() const
  {
    return impl->history.old_solution;
  }

  template <int dim, int degree>
  const Mapping<dim> &
  NavierStokesSolver<dim, degree>::mapping() const
  {
    return impl->discretization.mapping;
  }

  template <int dim, int degree>
  double
  NavierStokesSolver<dim, degree>::cell_size() const
  {
    return impl->discretization.h_min;
  }



  template class NavierStokesSolver<2, 2>;
  template class NavierStokesSolver<2, 3>;
  template class NavierStokesSolver<3, 2>;
  template class NavierStokesSolver<3, 3>;
} // namespace MeltDEM::Flow
