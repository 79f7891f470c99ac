// softgrain-full: every command of softgrain, with deal.II, Trilinos and MPI. The
// `softgrain` front end (main.cc) runs the fc2d solver itself and hands everything
// else to this program, next to it in the same folder.
#include <softgrain/app/command_line.h>

#include <deal.II/base/mpi.h>

#include <iostream>

int
main(int argc, char **argv)
{
  // MPI only where a scene is built: the parameter listing and the fc2d solver are
  // serial, and OpenMPI's start-up would be most of their run time
  if (!softgrain::command_builds_scene(argc, argv))
    return softgrain::command_line(argc, argv, std::cout, std::cerr);
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return softgrain::command_line(argc, argv, std::cout, std::cerr);
}
