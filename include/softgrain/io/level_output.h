#pragma once

#include <softgrain/body/deformable_body.h>
#include <softgrain/contact/rigid_wall.h>
#include <softgrain/io/output_directory.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace softgrain
{
  /// The files a contact scene writes at the end of a level: one VTU per body
  /// (vtu/level-LLLL-body-BBBBB.vtu) indexed by solution.pvd (one time step per level,
  /// one part per body), and snapshots of the deformed bodies coloured by J - 1 with
  /// the box (CSV, postprocess/plot_snapshot.py).
  class LevelOutput
  {
  public:
    explicit LevelOutput(const OutputDirectory &directory);

    /// VTU of every body at level @p level (from 1) and the PVD index of all so far.
    void
    write_vtu(unsigned int level, const std::vector<const DeformableBody<2> *> &bodies);

    /// snapshot_@p name.csv (every cell's deformed outline and J - 1) and
    /// box_@p name.csv (the walls' positions: x_min, x_max, y_min, y_max).
    void
    write_snapshot(const std::string                            &name,
                   unsigned int                                  level,
                   double                                        P_over_E,
                   const std::vector<const DeformableBody<2> *> &bodies,
                   const std::vector<RigidWall>                 &box) const;

    /// the VTU files written so far (checkpoints)
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &datasets &n_parts;
    }

  private:
    const OutputDirectory                      *output;
    std::vector<std::pair<double, std::string>> datasets; ///< (level, file)
    unsigned int                                n_parts = 1;
  };
} // namespace softgrain
