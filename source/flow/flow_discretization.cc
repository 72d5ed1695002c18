#include <meltdem/core/dof_numbering.h>
#include <meltdem/core/exceptions.h>

#include "flow_discretization.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>

namespace MeltDEM::Flow
{
  template <int dim, int degree>
  FlowDiscretization<dim, degree>::FlowDiscretization(
    const parallel::distributed::Triangulation<dim> &mesh,
    const BoundaryConditions<dim>                   &boundary_conditions)
    : mesh(mesh)
    , boundary(boundary_conditions)
    , mapping(degree)
    , fe_u(FE_Q<dim>(degree), dim)
    , fe_p(degree - 1)
    , dof_u(mesh)
    , dof_p(mesh)
  {
  }



  template <int dim, int degree>
  std::set<types::boundary_id>
  FlowDiscretization<dim, degree>::mesh_boundary_ids() const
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



  template <int dim, int degree>
  std::set<types::boundary_id>
  FlowDiscretization<dim, degree>::outflow_ids() const
  {
    std::set<types::boundary_id> outflow;
    for (const auto id : mesh_boundary_ids())
      {
        bool has_condition =
          boundary.dirichlet.count(id) || boundary.free_slip.count(id);
        for (const auto &[a, b, d] : boundary.periodic)
          has_condition |= id == a || id == b;
        if (!has_condition)
          outflow.insert(id);
      }
    return outflow;
  }



  template <int dim, int degree>
  void
  FlowDiscretization<dim, degree>::make_periodicity_constraints(
    const DoFHandler<dim>     &dof,
    AffineConstraints<double> &c) const
  {
    for (const auto &[a, b, d] : boundary.periodic)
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
  template <int dim, int degree>
  void
  FlowDiscretization<dim, degree>::add_level_periodicity_constraints(
    const unsigned int         level,
    AffineConstraints<double> &c) const
  {
    if (boundary.periodic.empty())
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
              for (const auto &[a, b, d] : boundary.periodic)
                is_upper |= id == b;
              if (!is_upper)
                continue;
              cell->face(f)->get_mg_dof_indices(level, slave, 0);
              cell->periodic_neighbor(f)
                ->face(cell->periodic_neighbor_face_no(f))
                ->get_mg_dof_indices(level, master, 0);
              for (unsigned int i = 0; i < n; ++i)
                if (c.can_store_line(slave[i]) && !c.is_constrained(slave[i]) &&
                    slave[i] != master[i])
                  {
                    c.add_line(slave[i]);
                    c.add_entry(slave[i], master[i], 1.);
                  }
            }
  }



  template <int dim, int degree>
  void
  FlowDiscretization<dim, degree>::check_boundary_conditions() const
  {
    const auto  ids = mesh_boundary_ids();
    std::string known;
    for (const auto id : ids)
      known += (known.empty() ? "" : ", ") + std::to_string(id);
    std::map<types::boundary_id, unsigned int> uses;
    for (const auto &bc : boundary.dirichlet)
      ++uses[bc.first];
    for (const auto id : boundary.free_slip)
      ++uses[id];
    for (const auto &[a, b, d] : boundary.periodic)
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
              for (const auto &[a, b, d] : boundary.periodic)
                if (id == a || id == b)
                  {
                    if (!cell->has_periodic_neighbor(f))
                      unmatched = true;
                    else if (cell->periodic_neighbor_is_coarser(f) ||
                             cell->periodic_neighbor(f)->has_children())
                      hanging = true;
                  }
              if (boundary.free_slip.count(id) == 0)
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



  template <int dim, int degree>
  void
  FlowDiscretization<dim, degree>::setup()
  {
    dof_u.distribute_dofs(fe_u);
    dof_u.distribute_mg_dofs();
    dof_p.distribute_dofs(fe_p);
    // the same numbering for the same mesh, however it was made (restarts
    // continue bit for bit)
    renumber_dofs_by_tree_order(dof_u);
    renumber_dofs_by_tree_order(dof_p);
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
    for (const auto &bc : boundary.dirichlet)
      VectorTools::interpolate_boundary_values(mapping,
                                               dof_u,
                                               bc.first,
                                               Functions::ZeroFunction<dim>(
                                                 dim),
                                               constraints_u);
    if (!boundary.free_slip.empty())
      VectorTools::compute_no_normal_flux_constraints(dof_u,
                                                      0,
                                                      boundary.free_slip,
                                                      constraints_u,
                                                      mapping);
    constraints_p.reinit(relevant_p);
    DoFTools::make_hanging_node_constraints(dof_p, constraints_p);
    make_periodicity_constraints(dof_p, constraints_p);
    if (!boundary.periodic.empty())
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
    for (const auto &bc : boundary.dirichlet)
      dirichlet_ids.insert(bc.first);
    mg_constrained.make_zero_boundary_constraints(dof_u, dirichlet_ids);
    for (const auto id : boundary.free_slip)
      mg_constrained.make_no_normal_flux_constraints(dof_u, id, 0);
    mg_data.resize(0, n_levels - 1);
    mg_transfer = std::make_unique<PeriodicMGTransfer<dim>>(mg_constrained);
    for (unsigned int level = 0; level < n_levels; ++level)
      {
        IndexSet relevant;
        DoFTools::extract_locally_relevant_level_dofs(dof_u, level, relevant);
        AffineConstraints<double> level_constraints;
        level_constraints.reinit(relevant);
        level_constraints.add_lines(mg_constrained.get_boundary_indices(level));
        add_level_periodicity_constraints(level, level_constraints);
        level_constraints.close();
        mg_transfer->set_level_periodicity(level,
                                           level_constraints,
                                           dof_u.locally_owned_mg_dofs(level),
                                           mesh.get_communicator());
        typename MatrixFree<dim, float>::AdditionalData lad;
        lad.tasks_parallel_scheme =
          MatrixFree<dim, float>::AdditionalData::none;
        lad.mapping_update_flags = update_values | update_gradients |
                                   update_JxW_values | update_quadrature_points;
        lad.mg_level   = level;
        mg_data[level] = std::make_shared<MatrixFree<dim, float>>();
        mg_data[level]->reinit(mapping,
                               dof_u,
                               level_constraints,
                               QGauss<1>(degree + 1),
                               lad);
      }
    mg_transfer->build(dof_u);
  }



  template <int dim, int degree>
  void
  FlowDiscretization<dim, degree>::initialize(BlockVector &v) const
  {
    v.reinit(2);
    mf.initialize_dof_vector(v.block(0), u_constrained);
    mf.initialize_dof_vector(v.block(1), p_index);
    v.collect_sizes();
  }



  template <int dim, int degree>
  DistributedVector<double>
  FlowDiscretization<dim, degree>::plain_copy(
    const DistributedVector<double> &v) const
  {
    DistributedVector<double> w;
    mf.initialize_dof_vector(w, u_plain);
    w.copy_locally_owned_data_from(v);
    w.update_ghost_values();
    return w;
  }



  template <int dim, int degree>
  DistributedVector<double>
  FlowDiscretization<dim, degree>::relevant_copy(
    const DistributedVector<double> &v,
    const DoFHandler<dim>           &dof)
  {
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(dof, relevant);
    DistributedVector<double> w(dof.locally_owned_dofs(),
                                relevant,
                                dof.get_triangulation().get_communicator());
    w.copy_locally_owned_data_from(v);
    w.update_ghost_values();
    return w;
  }



  template <int dim, int degree>
  void
  FlowDiscretization<dim, degree>::dirichlet_lifting(
    DistributedVector<double> &lift) const
  {
    AffineConstraints<double> values;
    {
      IndexSet relevant;
      DoFTools::extract_locally_relevant_dofs(dof_u, relevant);
      values.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dof_u, values);
      for (const auto &bc : boundary.dirichlet)
        VectorTools::interpolate_boundary_values(mapping,
                                                 dof_u,
                                                 bc.first,
                                                 *bc.second,
                                                 values);
      values.close();
    }
    values.distribute(lift);
  }



  template class FlowDiscretization<2, 2>;
  template class FlowDiscretization<2, 3>;
  template class FlowDiscretization<3, 2>;
  template class FlowDiscretization<3, 3>;
} // namespace MeltDEM::Flow
