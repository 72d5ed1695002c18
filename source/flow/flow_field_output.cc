#include <meltdem/flow/flow_field_output.h>

#include <string>
#include <vector>

namespace MeltDEM::Flow
{
  template <int dim, int degree>
  void
  add_flow_fields(DataOut<dim>                          &out,
                  const NavierStokesSolver<dim, degree> &solver)
  {
    const std::vector<std::string> names(dim, "velocity");
    const std::vector<DataComponentInterpretation::DataComponentInterpretation>
      kinds(dim, DataComponentInterpretation::component_is_part_of_vector);
    out.attach_dof_handler(solver.velocity_dof_handler());
    out.add_data_vector(solver.solution().block(0),
                        names,
                        DataOut<dim>::type_dof_data,
                        kinds);
    out.add_data_vector(solver.pressure_dof_handler(),
                        solver.solution().block(1),
                        "pressure");
  }



  template void
  add_flow_fields(DataOut<2> &, const NavierStokesSolver<2, 2> &);
  template void
  add_flow_fields(DataOut<2> &, const NavierStokesSolver<2, 3> &);
  template void
  add_flow_fields(DataOut<3> &, const NavierStokesSolver<3, 2> &);
  template void
  add_flow_fields(DataOut<3> &, const NavierStokesSolver<3, 3> &);
} // namespace MeltDEM::Flow
