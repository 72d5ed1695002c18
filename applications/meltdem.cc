// meltdem: runs any MeltDEM scene from a parameter file; see README.md.
#include <deal.II/base/mpi.h>

#include <iostream>

#include "command_line.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return MeltDEM::Application::run_application(argc,
                                               argv,
                                               std::cout,
                                               std::cerr);
}
