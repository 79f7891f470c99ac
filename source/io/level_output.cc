#include <softgrain/io/csv_table.h>
#include <softgrain/io/level_output.h>

#include <filesystem>
#include <iomanip>
#include <sstream>

namespace softgrain
{
  LevelOutput::LevelOutput(const OutputDirectory &directory)
      : output(&directory)
  {
  }

  void
  LevelOutput::write_vtu(const unsigned int                            level,
                         const std::vector<const DeformableBody<2> *> &bodies)
  {
    std::filesystem::create_directories(output->file("vtu"));
    n_parts = bodies.size();
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        std::ostringstream name;
        name << "vtu/level-" << std::setw(4) << std::setfill('0') << level << "-body-"
             << std::setw(5) << b << ".vtu";
        bodies[b]->write_vtu(output->file(name.str()), bodies[b]->displacement());
        datasets.emplace_back(level, name.str());
      }
    // ParaView: one time step per level, one part per body (deal.II's
    // write_pvd_record has no parts)
    std::ostringstream xml;
    xml << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" "
           "version=\"0.1\">\n<Collection>\n";
    for (std::size_t i = 0; i < datasets.size(); ++i)
      xml << "  <DataSet timestep=\"" << datasets[i].first << "\" part=\"" << i % n_parts
          << "\" file=\"" << datasets[i].second << "\"/>\n";
    xml << "</Collection>\n</VTKFile>\n";
    output->write_atomically("solution.pvd", xml.str());
  }

  void
  LevelOutput::write_snapshot(const std::string                            &name,
                              const unsigned int                            level,
                              const double                                  P_over_E,
                              const std::vector<const DeformableBody<2> *> &bodies,
                              const std::vector<RigidWall>                 &box) const
  {
    std::vector<std::string> columns = {"level", "P_over_E", "body", "cell"};
    for (unsigned int p = 0; p < 8; ++p)
      {
        columns.push_back("x" + std::to_string(p));
        columns.push_back("y" + std::to_string(p));
      }
    columns.push_back("J_minus_1");
    CsvTable snapshot(columns);
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        const auto outlines = bodies[b]->cell_outlines(bodies[b]->displacement());
        for (std::size_t c = 0; c < outlines.size(); ++c)
          {
            snapshot.new_row();
            snapshot.set("level", double(level));
            snapshot.set("P_over_E", P_over_E);
            snapshot.set("body", double(b));
            snapshot.set("cell", double(c));
            for (unsigned int p = 0; p < 8; ++p)
              {
                snapshot.set("x" + std::to_string(p), outlines[c].points[p][0]);
                snapshot.set("y" + std::to_string(p), outlines[c].points[p][1]);
              }
            snapshot.set("J_minus_1", outlines[c].J_minus_1);
          }
      }
    output->write_atomically("snapshot_" + name + ".csv", snapshot.to_string());
    CsvTable walls({"x_min", "x_max", "y_min", "y_max"});
    walls.new_row();
    walls.set("x_min", box[0].position);
    walls.set("x_max", -box[1].position);
    walls.set("y_min", box[2].position);
    walls.set("y_max", -box[3].position);
    output->write_atomically("box_" + name + ".csv", walls.to_string());
  }
} // namespace softgrain
