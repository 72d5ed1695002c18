// meltdem: runs any MeltDEM scene from a parameter file; see README.md.
#include <meltdem/core/application.h>

#include <deal.II/base/mpi.h>

#include <iostream>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return MeltDEM::Core::run_application(argc, argv, std::cout, std::cerr);
}
