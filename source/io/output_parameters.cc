#include <softgrain/io/output_parameters.h>

namespace softgrain
{
  void
  OutputParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.declare_entry("Output directory",
                      "out",
                      Patterns::DirectoryName(),
                      "Folder for statistics.csv, summary.json, convergence.csv and "
                      "VTU/PVD files; created if missing.");
    prm.enter_subsection("Output");
    prm.declare_entry("Write VTU",
                      "false",
                      Patterns::Bool(),
                      "Write VTU files (ParaView) with the displacement and J - 1, and "
                      "a PVD index: per converged load step (static scenes) or per "
                      "level and body (contact scenes).");
    prm.declare_entry("Progress interval",
                      "100",
                      Patterns::Integer(0, 100000000),
                      "Steps between two progress lines inside a pressure level of "
                      "the contact scenes (time split, forces, contacts); 0: only "
                      "the line per level [-].");
    prm.declare_entry("Overwrite",
                      "true",
                      Patterns::Bool(),
                      "When the Output directory holds the files of another run "
                      "(listed in its run_files.txt): true removes them all before "
                      "this run writes its first file, so the folder never holds a "
                      "mix of two runs; false refuses to run (exit 2).");
    prm.declare_entry("Write checkpoints",
                      "true",
                      Patterns::Bool(),
                      "Contact scenes: write the run's whole state to checkpoint.bin "
                      "(and keep the one before as checkpoint.previous.bin) at the end "
                      "of every level, every 'Checkpoint interval' and when stopped by "
                      "SIGINT / SIGTERM, so that 'softgrain --resume DIR' goes on "
                      "from it.");
    prm.declare_entry("Checkpoint interval",
                      "600",
                      Patterns::Double(0, 1e9),
                      "Wall time between two checkpoints inside a level; 0: only at "
                      "the end of a level (and when stopped) [s].");
    prm.leave_subsection();
  }

  void
  OutputParameters::parse(dealii::ParameterHandler &prm)
  {
    directory = prm.get("Output directory");
    prm.enter_subsection("Output");
    write_vtu           = prm.get_bool("Write VTU");
    progress_interval   = prm.get_integer("Progress interval");
    overwrite           = prm.get_bool("Overwrite");
    checkpoints         = prm.get_bool("Write checkpoints");
    checkpoint_interval = prm.get_double("Checkpoint interval");
    prm.leave_subsection();
  }
} // namespace softgrain
