// softgrain: soft granular assemblies with deal.II and non-smooth contact dynamics.
//
// The front end. Loading deal.II (its ~200 shared libraries and their symbol
// relocations) costs 0.3 s before main runs, 3000 times a small contact solve; so this
// executable does not link it. It solves fc2d problems itself and replaces itself
// (execv, the same process) with softgrain-full, next to it, for every other command.
#include <softgrain/app/fc2d_command.h>

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

int
main(int argc, char **argv)
{
  if (argc >= 2 && std::strcmp(argv[1], "--solve-fc2d") == 0)
    return softgrain::fc2d_command(argc, argv, std::cout, std::cerr);

  std::error_code             error;
  const std::filesystem::path self =
      std::filesystem::read_symlink("/proc/self/exe", error);
  const std::string full =
      (error ? std::filesystem::path(argv[0]).parent_path() : self.parent_path()) /
      "softgrain-full";
  // argv as given: the messages of softgrain-full name the command the user typed
  execv(full.c_str(), argv);
  std::cerr << "softgrain: error: cannot run " << full << " (" << std::strerror(errno)
            << "): it is built and installed beside softgrain" << std::endl;
  return 1;
}
