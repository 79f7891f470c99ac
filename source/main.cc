// softgrain: soft granular assemblies with deal.II and non-smooth contact dynamics.
#include <softgrain/app/command_line.h>

#include <deal.II/base/mpi.h>

#include <iostream>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return softgrain::command_line(argc, argv, std::cout, std::cerr);
}
