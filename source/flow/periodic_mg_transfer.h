#ifndef meltdem_flow_periodic_mg_transfer_h
#define meltdem_flow_periodic_mg_transfer_h

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/multigrid/mg_transfer_matrix_free.h>

#include <memory>
#include <utility>
#include <vector>

namespace MeltDEM::Flow
{
  using namespace dealii;

  /**
   * The matrix-free multigrid transfer with the periodicity of the levels.
   * deal.II 9.4's MGTransferMatrixFree works cell by cell and knows the
   * boundary and refinement-edge DoFs, not the level periodicity the level
   * operators use (a DoF on the upper face of a pair is a slave of its
   * partner on the lower face; FlowDiscretization). The level operators read
   * and write masters only, so
   *  - prolongation read the coarse slaves, which no smoother sets (0): the
   *    coarse correction was wrong next to every periodic face;
   *  - restriction left on the coarse slaves the share of the residual the
   *    cells on the upper side give, which the coarse operator ignores.
   * With u = C u~ (C copying masters to slaves), the transfer between free
   * DoFs is P = C_f^+ P_cells C_c and R = P^T = C_c^T P_cells^T C_f^+T:
   * before prolongation the coarse slaves are set from their masters, after
   * restriction the coarse slaves are added to their masters and zeroed. At
   * the finest level the active vector (its own periodicity constraints,
   * possibly oriented the other way) is brought into the level's form in
   * copy_to_mg() and back in copy_from_mg(). Measured on a settling disk
   * next to a periodic face (tests/app/periodic_disk_2d.prm): doc/
   * flow_solver.md, "Periodic".
   */
  template <int dim>
  class PeriodicMGTransfer : public MGTransferMatrixFree<dim, float>
  {
  public:
    using Base   = MGTransferMatrixFree<dim, float>;
    using Vector = LinearAlgebra::distributed::Vector<float>;

    using Base::Base;

    /// The lines of @p constraints (level @p level) that constrain a DoF of
    /// @p owned to others: the periodicity (boundary rows have no entries).
    void
    set_level_periodicity(const unsigned int               level,
                          const AffineConstraints<double> &constraints,
                          const IndexSet                  &owned,
                          const MPI_Comm                   comm)
    {
      if (lines.size() <= level)
        {
          lines.resize(level + 1);
          partitioners.resize(level + 1);
          any_lines.resize(level + 1, false);
        }
      lines[level].clear();
      IndexSet ghosts(owned.size());
      for (const auto &line : constraints.get_lines())
        if (!line.entries.empty() && owned.is_element(line.index))
          {
            lines[level].push_back({line.index, line.entries});
            for (const auto &entry : line.entries)
              if (!owned.is_element(entry.first))
                ghosts.add_index(entry.first);
          }
      // the level vectors the multigrid hands over need not hold the
      // masters among their ghosts: the slaves are set and condensed on a
      // vector of this layout
      partitioners[level] =
        std::make_shared<Utilities::MPI::Partitioner>(owned, ghosts, comm);
      // the condensing is collective: all ranks or none
      any_lines[level] =
        Utilities::MPI::logical_or(!lines[level].empty(), comm);
    }

    void
    prolongate(const unsigned int to_level,
               Vector            &dst,
               const Vector      &src) const override
    {
      if (periodic(to_level - 1))
        Base::prolongate(to_level, dst, with_slaves(to_level - 1, src));
      else
        Base::prolongate(to_level, dst, src);
    }

    void
    prolongate_and_add(const unsigned int to_level,
                       Vector            &dst,
                       const Vector      &src) const override
    {
      if (periodic(to_level - 1))
        Base::prolongate_and_add(to_level, dst, with_slaves(to_level - 1, src));
      else
        Base::prolongate_and_add(to_level, dst, src);
    }

    void
    restrict_and_add(const unsigned int from_level,
                     Vector            &dst,
                     const Vector      &src) const override
    {
      Base::restrict_and_add(from_level, dst, src);
      condense(from_level - 1, dst);
    }

    /// The active vector @p src onto the levels, its finest level in the
    /// level periodicity's form (slaves' shares on their masters).
    template <typename InVector>
    void
    copy_to_mg(const DoFHandler<dim> &dof_handler,
               MGLevelObject<Vector> &dst,
               const InVector        &src) const
    {
      Base::copy_to_mg(dof_handler, dst, src);
      for (unsigned int level = dst.min_level(); level <= dst.max_level();
           ++level)
        condense(level, dst[level]);
    }

    /// The levels' solution @p src onto the active vector @p dst, with every
    /// level's slaves set from their masters first (the active constraints
    /// may read the level's slaves as their masters). The slaves of @p src
    /// are scratch values of the V-cycle: setting them changes nothing else.
    template <typename OutVector>
    void
    copy_from_mg(const DoFHandler<dim>       &dof_handler,
                 OutVector                   &dst,
                 const MGLevelObject<Vector> &src) const
    {
      auto &levels = const_cast<MGLevelObject<Vector> &>(src);
      for (unsigned int level = levels.min_level(); level <= levels.max_level();
           ++level)
        set_slaves(level, levels[level]);
      Base::copy_from_mg(dof_handler, dst, src);
    }

  private:
    struct Line
    {
      types::global_dof_index                                 slave;
      std::vector<std::pair<types::global_dof_index, double>> masters;
    };
    /// per level the periodicity lines of the DoFs this rank owns, and the
    /// layout of the owned DoFs with their lines' masters as ghosts
    std::vector<std::vector<Line>> lines;
    std::vector<std::shared_ptr<const Utilities::MPI::Partitioner>>
                      partitioners;
    std::vector<bool> any_lines;

    /// Whether some rank has periodicity lines on @p level.
    bool
    periodic(const unsigned int level) const
    {
      return level < any_lines.size() && any_lines[level];
    }

    /// v with the slaves of @p level set from their masters.
    Vector
    with_slaves(const unsigned int level, const Vector &v) const
    {
      Vector copy(v);
      set_slaves(level, copy);
      return copy;
    }

    void
    set_slaves(const unsigned int level, Vector &v) const
    {
      if (!periodic(level))
        return;
      Vector masters(partitioners[level]);
      masters.copy_locally_owned_data_from(v);
      masters.update_ghost_values();
      for (const auto &line : lines[level])
        {
          double value = 0;
          for (const auto &[master, weight] : line.masters)
            value += weight * masters(master);
          v(line.slave) = value;
        }
      v.zero_out_ghost_values();
    }

    /// v's slaves of @p level added to their masters and zeroed (the
    /// transpose of set_slaves()).
    void
    condense(const unsigned int level, Vector &v) const
    {
      if (!periodic(level))
        return;
      Vector sums(partitioners[level]);
      sums.copy_locally_owned_data_from(v);
      for (const auto &line : lines[level])
        {
          const double value = sums(line.slave);
          sums(line.slave)   = 0;
          for (const auto &[master, weight] : line.masters)
            sums(master) += weight * value;
        }
      sums.compress(VectorOperation::add);
      v.zero_out_ghost_values();
      v.copy_locally_owned_data_from(sums);
    }
  };
} // namespace MeltDEM::Flow

#endif
