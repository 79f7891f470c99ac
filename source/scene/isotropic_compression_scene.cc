#include <softgrain/analysis/bulk_modulus_models.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/body/body_meshes.h>
#include <softgrain/io/csv_table.h>
#include <softgrain/io/json_summary.h>
#include <softgrain/scene/isotropic_compression_scene.h>

#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>
#include <tuple>

namespace softgrain
{
  void
  IsotropicCompressionScene::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Sample");
    prm.declare_entry("Number of particles",
                      "64",
                      Patterns::Integer(2, 100000),
                      "N_p, the number of disks [-].");
    prm.declare_entry("Diameter ratio",
                      "1.5",
                      Patterns::Double(1, 3),
                      "d_max / d_min; diameters uniform in [d_min, ratio d_min], scaled "
                      "to a mean of exactly 1 [-].");
    prm.declare_entry(
        "Initial solid fraction",
        "0.7",
        Patterns::Double(0.05, 0.9),
        "Sets the square box: side^2 = total disk area / this. The disks are "
        "deposited geometrically from the bottom (each at the lowest place touching "
        "two supports); a fraction whose deposit does not fit in the box is an error "
        "[-].");
    prm.declare_entry("Random seed",
                      "1",
                      Patterns::Integer(0, 2147483647),
                      "Seed of the diameters (mt19937_64); same seed, same sample [-].");
    prm.leave_subsection();
    prm.enter_subsection("Analysis");
    prm.declare_entry(
        "Single-particle b",
        "0.133",
        Patterns::Double(1e-3, 10),
        "b of the single-particle law used in Eq. (k2); the default is "
        "the value prm/single_particle.prm measures (the paper: 0.12) [-].");
    prm.declare_entry("Model k",
                      "5",
                      Patterns::Double(0, 100),
                      "k of Z - Z_0 = k (phi - phi_0)^alpha in Eq. (k2) (the paper: 5) "
                      "[-].");
    prm.declare_entry("Model alpha",
                      "0.5",
                      Patterns::Double(0.01, 10),
                      "alpha in Eq. (k2) (the paper: 0.5) [-].");
    prm.declare_entry("Fit above solid fraction",
                      "0.85",
                      Patterns::Double(0, 1),
                      "phi_max of Eq. (k2) is fitted, and the R^2 of Eqs. (k1) and (k2) "
                      "measured, on the levels with phi above this [-].");
    prm.leave_subsection();
    prm.enter_subsection("Parallel");
    prm.declare_entry("Threads",
                      "0",
                      Patterns::Integer(0, 1024),
                      "Threads for the per-body work (0: all cores); results do not "
                      "depend on it [-].");
    prm.leave_subsection();
    BodyContact::Parameters::declare(prm);
  }

  IsotropicCompressionScene::IsotropicCompressionScene(dealii::ParameterHandler &prm,
                                                       std::ostream             *log_)
      : output(prm.get("Output directory"))
      , common(prm)
      , log(log_)
  {
    {
      // the whole parameter set of the run, written beside its results
      std::ostringstream text;
      prm.print_parameters(text, dealii::ParameterHandler::OutputStyle::ShortPRM);
      parameters_used = text.str();
    }
    body_contact_parameters.parse(prm);
    body_contact_parameters.enabled = true;
    programme.parse(prm);
    equilibrium.parse(prm);
    if (common.wall_parameters.mode != RigidWall::Mode::pressure)
      throw InputError("Walls/Mode must be pressure for Scene = isotropic_compression");

    refinement            = common.refinement;
    const double max_dofs = common.max_dofs;
    prm.enter_subsection("Sample");
    n_particles    = prm.get_integer("Number of particles");
    diameter_ratio = prm.get_double("Diameter ratio");
    initial_phi    = prm.get_double("Initial solid fraction");
    seed           = prm.get_integer("Random seed");
    prm.leave_subsection();
    prm.enter_subsection("Analysis");
    model_b     = prm.get_double("Single-particle b");
    model_k     = prm.get_double("Model k");
    model_alpha = prm.get_double("Model alpha");
    fit_from    = prm.get_double("Fit above solid fraction");
    prm.leave_subsection();
    prm.enter_subsection("Parallel");
    threads = prm.get_integer("Threads");
    prm.leave_subsection();

    const unsigned int k = common.fe_parameters.degree;
    const double       dofs =
        2.0 * std::pow(k * std::sqrt(5.0 * std::pow(4.0, refinement)) + 1, 2);
    if (dofs * n_particles > max_dofs)
      throw InputError(
          "parameter 'Mesh/Global refinement' = " + std::to_string(refinement) +
          " with degree " + std::to_string(k) + " and " + std::to_string(n_particles) +
          " particles exceeds 'Mesh/Maximum DoFs' (all bodies together)");

    // the sample: diameters, box, geometric deposit
    const auto diameters = random_diameters(n_particles, diameter_ratio, seed);
    double     area      = 0;
    for (const double d : diameters)
      area += M_PI * d * d / 4;
    side       = std::sqrt(area / initial_phi);
    d_min      = *std::min_element(diameters.begin(), diameters.end());
    disks      = deposit_disks(diameters, side);
    double top = 0;
    for (const auto &disk : disks)
      top = std::max(top, disk.centre[1] + 0.5 * disk.diameter);
    if (disks.size() != diameters.size() || top > side)
      {
        std::ostringstream message;
        message << "parameter 'Sample/Initial solid fraction' = " << initial_phi
                << " cannot be placed: the geometric deposit of " << n_particles
                << " disks reaches a height of " << top << " in a square box of side "
                << side << " (the deposit itself reaches phi ~0.8; lower the fraction)";
        throw InputError(message.str());
      }
  }

  std::vector<IsotropicCompressionScene::LevelResult>
  IsotropicCompressionScene::compress(const bool write_files)
  {
    dealii::MultithreadInfo::set_thread_limit(
        threads == 0 ? dealii::numbers::invalid_unsigned_int : threads);
    dealii::Timer timer;

    // bodies: one triangulation per disk
    std::vector<std::unique_ptr<DeformableBody<2>>> bodies;
    std::vector<DeformableBody<2> *>                pointers;
    std::vector<double>                             area_0, radii;
    double                                          mean_diameter = 0;
    for (const auto &disk : disks)
      {
        bodies.push_back(
            std::make_unique<DeformableBody<2>>(common.fe_parameters, common.law));
        body_meshes::disk(
            bodies.back()->triangulation(), disk.centre, 0.5 * disk.diameter, refinement);
        bodies.back()->setup();
        pointers.push_back(bodies.back().get());
        area_0.push_back(bodies.back()->reference_volume());
        radii.push_back(0.5 * disk.diameter);
        mean_diameter += disk.diameter / disks.size();
      }

    // walls: left x = 0, right x = side, bottom y = 0, top y = side; n.x = s
    std::vector<RigidWall> walls(4);
    const char            *names[4]      = {"left", "right", "bottom", "top"};
    const double           normals[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (unsigned int w = 0; w < 4; ++w)
      {
        walls[w].name      = names[w];
        walls[w].normal[0] = normals[w][0];
        walls[w].normal[1] = normals[w][1];
        walls[w].position  = w % 2 == 0 ? 0.0 : -side;
        walls[w].mode      = RigidWall::Mode::pressure;
        walls[w].mass      = common.wall_parameters.mass;
        walls[w].friction  = common.wall_parameters.friction;
      }
    auto width = [&]() {
      return -(walls[0].position + walls[1].position);
    };
    auto height = [&]() {
      return -(walls[2].position + walls[3].position);
    };
    auto set_lengths = [&]() {
      walls[0].length = walls[1].length = height();
      walls[2].length = walls[3].length = width();
    };
    set_lengths();

    MoreauJeanIntegrator integrator(pointers,
                                    walls,
                                    common.time_parameters,
                                    common.contact_parameters,
                                    common.linear_parameters,
                                    body_contact_parameters,
                                    mean_diameter);
    if (log)
      {
        std::size_t n_dofs = 0;
        for (const auto &body : bodies)
          n_dofs += body->n_dofs();
        *log << "isotropic compression: " << disks.size() << " disks, Q"
             << common.fe_parameters.degree << " refinement " << refinement << ", "
             << n_dofs << " DoFs, box " << side << " (phi " << initial_phi << "), mu "
             << body_contact_parameters.friction << ", "
             << dealii::MultithreadInfo::n_threads() << " threads" << std::endl;
      }

    const double             E                 = common.law.youngs_modulus();
    const unsigned int       progress_interval = common.progress_interval;
    std::vector<LevelResult> levels;
    const auto              &P = programme.levels;
    double                   h = common.time_parameters.time_step, h_cap = h;
    // a cut lowers the cap on h; 20 accepted steps in a row raise it again by 1 / 0.75,
    // up to Time step (most cuts are one contact solve that missed its tolerance, and
    // a cap that only falls leaves the later levels at a tenth of the step). Each cut
    // doubles that interval for the rest of the level: a cap raised back every 20
    // steps to an h that fails again made a periodic orbit of the packing (9 disks at
    // P/E = 0.3: a cut every 20 steps, each throwing the box by 4e-4 d, for 5000 steps)
    constexpr unsigned int cap_growth_steps    = 20;
    constexpr unsigned int max_growth_interval = cap_growth_steps << 8;
    unsigned int           accepted_in_a_row   = 0;
    unsigned int           growth_interval     = cap_growth_steps;
    std::vector<std::pair<double, std::string>> pvd;
    // the granular state of the current contact forces (Love-Weber over the box),
    // stresses in units of E; rattlers: fewer than 3 loaded contacts without
    // friction, 2 with
    const unsigned int min_contacts = body_contact_parameters.friction > 0 ? 2 : 3;
    // the pressure the walls' contact forces exert, mean over the four walls
    const auto wall_pressure = [&]() {
      double pressure = 0;
      for (unsigned int w = 0; w < 4; ++w)
        pressure += integrator.wall_contact_force(w) / walls[w].length / 4;
      return pressure;
    };
    const auto granular_now = [&]() {
      std::vector<Point<2>> centroids(bodies.size());
      for (unsigned int b = 0; b < bodies.size(); ++b)
        centroids[b] = bodies[b]->current_centroid(bodies[b]->displacement());
      std::vector<ContactForce> forces;
      for (const auto &c : integrator.contacts())
        {
          const Tensor<1, 2> t({-c.normal[1], c.normal[0]});
          ContactForce       f;
          f.body  = c.body;
          f.other = c.wall >= 0 ? -1 - c.wall : static_cast<int>(c.other);
          f.force = c.force(0) * c.normal + c.force(1) * t;
          f.point = integrator.node_position(c.node, c.body);
          forces.push_back(f);
        }
      GranularState state = granular_state(
          forces, centroids, radii, width() * height(), mean_diameter, min_contacts);
      state.sigma /= E;
      state.pressure /= E;
      state.sigma_l /= E;
      return std::make_pair(state, forces.size());
    };
    for (std::size_t l = 0; l < P.size(); ++l)
      {
        LevelResult   row;
        dealii::Timer level_timer;
        row.applied_P_over_E = P[l];
        growth_interval      = cap_growth_steps;
        // raise the pressure in stages of at most 1.5x (a sudden jump throws the
        // assembly dynamically and makes steps fail)
        double stage = l == 0 ? P[0] : P[l - 1];
        do
          {
            stage = std::min(P[l], 1.5 * stage);
            for (auto &wall : walls)
              wall.pressure = stage * E;
            bool balanced = false;
            // (time, width, height) of the stage's last steps, for the averaged change
            std::deque<std::array<double, 3>> history{
                std::array<double, 3>{{0.0, width(), height()}}};
            double time = 0;
            while (!balanced)
              {
                if (row.steps >= equilibrium.max_steps)
                  throw SolverFailure("level " + std::to_string(l + 1) +
                                      " (P/E = " + std::to_string(P[l]) +
                                      ") not in equilibrium after " +
                                      std::to_string(equilibrium.max_steps) + " steps");
                const double h_taken = h;
                const auto   report  = integrator.step(h);
                row.assembly_seconds += report.assembly_seconds;
                row.factorization_seconds += report.factorization_seconds;
                row.condensation_seconds += report.condensation_seconds;
                row.detection_seconds += report.detection_seconds;
                row.contact_seconds += report.contact_seconds;
                row.contact_solves += report.contact_solves;
                row.active_set_iterations += report.active_set_iterations;
                row.primal_iterations += report.primal_iterations;
                row.active_set_factorisations += report.active_set_factorisations;
                row.body_factorisations += report.body_factorisations;
                if (!report.converged)
                  {
                    ++row.cuts;
                    if (log)
                      *log << "    cut: step of " << h << " s failed (" << report.failure
                           << "); retrying with " << h / 2 << " s" << std::endl;
                    h_cap             = std::min(h_cap, 0.75 * h);
                    accepted_in_a_row = 0;
                    growth_interval = std::min(2 * growth_interval, max_growth_interval);
                    h /= 2;
                    if (h < common.time_parameters.min_time_step)
                      throw SolverFailure("time step below the minimum at level " +
                                          std::to_string(l + 1) + ": " + report.failure);
                    continue;
                  }
                ++row.steps;
                row.mass_shifts += report.mass_shifts;
                row.newton_iterations += report.newton_iterations;
                row.nlgs_iterations += report.nlgs_iterations;
                row.nlgs_error = std::max(row.nlgs_error, report.nlgs_error);
                row.max_penetration =
                    std::max(row.max_penetration, report.max_penetration);
                row.penetration = report.max_penetration;
                set_lengths();
                if (++accepted_in_a_row % growth_interval == 0)
                  h_cap = std::min(common.time_parameters.time_step, h_cap / 0.75);
                h = std::min(h_cap, 1.5 * h);
                // the box size, not the wall positions: four pressure walls leave the
                // whole assembly free to drift
                // as a rate: scaled to a step of the prm's Time step, so that cut
                // steps do not pass the test more easily; over the last 'Averaging
                // steps' steps, so that the walls' jitter at the solver tolerance
                // averages out
                time += h_taken;
                history.push_back(std::array<double, 3>{{time, width(), height()}});
                if (history.size() > equilibrium.averaging_steps + 1)
                  history.pop_front();
                const auto  &then = history.front();
                const double moved =
                    std::max(std::abs(width() - then[1]), std::abs(height() - then[2])) *
                    common.time_parameters.time_step / (time - then[0]);
                double imbalance = 0;
                for (unsigned int w = 0; w < 4; ++w)
                  {
                    imbalance = std::max(imbalance,
                                         std::abs(integrator.wall_contact_force(w) -
                                                  walls[w].applied_force()) /
                                             walls[w].applied_force());
                  }
                balanced = history.size() == equilibrium.averaging_steps + 1 &&
                           moved <= equilibrium.position_tolerance * mean_diameter &&
                           imbalance <= equilibrium.force_tolerance;
                // the interior too: at rest, its stress is the walls'
                if (balanced && stage == P[l] && equilibrium.granular_tolerance > 0)
                  {
                    const double walls_pressure = wall_pressure();
                    balanced =
                        std::abs(granular_now().first.pressure * E - walls_pressure) <=
                        equilibrium.granular_tolerance * walls_pressure;
                    if (!balanced)
                      ++row.granular_rejections;
                  }
                if (log && progress_interval > 0 && row.steps % progress_interval == 0)
                  *log << "    level " << l + 1 << " step " << row.steps << ": h " << h
                       << ", wall force imbalance " << imbalance << ", box size change "
                       << moved / mean_diameter << " d (box " << width() / mean_diameter
                       << " x " << height() / mean_diameter << " d), kinetic energy "
                       << report.kinetic_energy << " (largest "
                       << report.max_body_kinetic_energy << ", body "
                       << report.most_kinetic_body << "), min det F " << report.min_J
                       << ", penetration " << report.max_penetration / mean_diameter
                       << " d (body " << report.deepest_body << "), contacts "
                       << report.active_contacts << "/" << report.candidates
                       << "; seconds so far: assembly " << row.assembly_seconds
                       << ", factorisation " << row.factorization_seconds
                       << ", condensation " << row.condensation_seconds << ", detection "
                       << row.detection_seconds << ", contact " << row.contact_seconds
                       << ", nlgs sweeps " << row.nlgs_iterations << ", contact solves "
                       << row.contact_solves << " (active set: sets "
                       << row.active_set_iterations << ", primal "
                       << row.primal_iterations << ", factorisations "
                       << row.active_set_factorisations << "), body factorisations "
                       << row.body_factorisations << std::endl;
              }
          }
        while (stage < P[l]);

        // --- measurements at equilibrium
        row.P_over_E = wall_pressure() / E;
        double solid = 0;
        for (unsigned int b = 0; b < bodies.size(); ++b)
          {
            const double A = bodies[b]->current_volume(bodies[b]->displacement());
            solid += A;
            row.max_area_change =
                std::max(row.max_area_change, std::abs(A - area_0[b]) / area_0[b]);
          }
        const double box = width() * height();
        row.phi_fe       = solid / box;
        // phi from the boundary polygons: the contact geometry (node-to-segment keeps
        // nodes outside the other bodies' polygons, not the curved element edges
        // between them), so sum of polygon areas <= box area; the finite-element areas
        // exceed the polygons by the edge bulges (2.5 % at 16 boundary nodes: a
        // regular 16-gon has 0.9745 of its circle's area, the Q2 disk 0.9992) and can
        // give phi > 1 near full compression
        double polygons = 0;
        for (unsigned int b = 0; b < bodies.size(); ++b)
          {
            const auto &nodes = integrator.nodes(b);
            for (unsigned int a = 0; a < nodes.size(); ++a)
              {
                const Point<2> p = integrator.node_position(a, b),
                               q = integrator.node_position((a + 1) % nodes.size(), b);
                polygons += 0.5 * (p[0] * q[1] - q[0] * p[1]);
              }
          }
        row.phi                                   = polygons / box;
        std::tie(row.granular, row.node_contacts) = granular_now();
        row.max_penetration /= d_min;
        row.penetration /= d_min;
        row.seconds = level_timer.wall_time();
        levels.push_back(row);

        if (write_files)
          {
            write_statistics(levels);
            if (common.write_vtu)
              {
                std::filesystem::create_directories(output.file("vtu"));
                for (unsigned int b = 0; b < bodies.size(); ++b)
                  {
                    std::ostringstream name;
                    name << "vtu/level-" << std::setw(4) << std::setfill('0') << l + 1
                         << "-body-" << std::setw(5) << b << ".vtu";
                    bodies[b]->write_vtu(output.file(name.str()),
                                         bodies[b]->displacement());
                    pvd.emplace_back(l + 1, name.str());
                  }
                // ParaView: one time step per level, one part per body
                std::ostringstream xml;
                xml << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" "
                       "version=\"0.1\">\n<Collection>\n";
                for (std::size_t i = 0; i < pvd.size(); ++i)
                  xml << "  <DataSet timestep=\"" << pvd[i].first << "\" part=\""
                      << i % bodies.size() << "\" file=\"" << pvd[i].second << "\"/>\n";
                xml << "</Collection>\n</VTKFile>\n";
                output.write_atomically("solution.pvd", xml.str());
              }
            if (l == 0 || l + 1 == P.size())
              {
                // the deformed assembly coloured by J - 1 (postprocess/plot_snapshot.py)
                CsvTable snapshot({"level", "P_over_E", "body",     "cell", "x0", "y0",
                                   "x1",    "y1",       "x2",       "y2",   "x3", "y3",
                                   "x4",    "y4",       "x5",       "y5",   "x6", "y6",
                                   "x7",    "y7",       "J_minus_1"});
                for (unsigned int b = 0; b < bodies.size(); ++b)
                  {
                    const auto outlines =
                        bodies[b]->cell_outlines(bodies[b]->displacement());
                    for (std::size_t c = 0; c < outlines.size(); ++c)
                      {
                        snapshot.new_row();
                        snapshot.set("level", double(l + 1));
                        snapshot.set("P_over_E", row.P_over_E);
                        snapshot.set("body", double(b));
                        snapshot.set("cell", double(c));
                        for (unsigned int p = 0; p < 8; ++p)
                          {
                            snapshot.set("x" + std::to_string(p),
                                         outlines[c].points[p][0]);
                            snapshot.set("y" + std::to_string(p),
                                         outlines[c].points[p][1]);
                          }
                        snapshot.set("J_minus_1", outlines[c].J_minus_1);
                      }
                  }
                output.write_atomically(l == 0 ? "snapshot_first.csv"
                                               : "snapshot_last.csv",
                                        snapshot.to_string());
                CsvTable walls_table({"x_min", "x_max", "y_min", "y_max"});
                walls_table.new_row();
                walls_table.set("x_min", walls[0].position);
                walls_table.set("x_max", -walls[1].position);
                walls_table.set("y_min", walls[2].position);
                walls_table.set("y_max", -walls[3].position);
                output.write_atomically(l == 0 ? "box_first.csv" : "box_last.csv",
                                        walls_table.to_string());
              }
          }
        if (log)
          {
            const double elapsed = timer.wall_time();
            *log << "  level " << std::setw(3) << l + 1 << "/" << P.size() << "  P/E "
                 << std::setw(10) << std::setprecision(4) << row.P_over_E << " (granular "
                 << std::setprecision(4) << row.granular.pressure << ")  phi "
                 << std::setw(8) << std::setprecision(6) << row.phi << "  Z "
                 << std::setprecision(3) << row.granular.Z << "  steps " << row.steps
                 << "  newton " << row.newton_iterations << "  nlgs "
                 << row.nlgs_iterations << "  elapsed " << std::setprecision(3) << elapsed
                 << " s  remaining ~" << std::setprecision(3)
                 << elapsed / (l + 1) * (P.size() - l - 1) << " s" << std::endl;
          }
      }
    return levels;
  }

  void
  IsotropicCompressionScene::write_statistics(
      const std::vector<LevelResult> &levels) const
  {
    std::vector<double> phi, P;
    for (const auto &row : levels)
      {
        phi.push_back(row.phi);
        P.push_back(row.P_over_E);
      }
    const auto K = bulk_modulus_models::finite_difference(phi, P);
    CsvTable   table({"level",
                      "applied_P_over_E",
                      "P_over_E",
                      "P_over_E_granular",
                      "sigma_xx",
                      "sigma_yy",
                      "sigma_xy",
                      "phi",
                      "phi_fe",
                      "eps_v",
                      "K_over_E",
                      "Z",
                      "contacts",
                      "node_contacts",
                      "rattlers",
                      "sigma_l",
                      "eps_l",
                      "max_penetration",
                      "penetration",
                      "area_change",
                      "newton_iterations",
                      "nlgs_iterations",
                      "nlgs_error",
                      "contact_solves",
                      "active_set_iterations",
                      "primal_iterations",
                      "active_set_factorisations",
                      "body_factorisations",
                      "granular_rejections",
                      "steps",
                      "cuts",
                      "mass_shifts",
                      "seconds",
                      "assembly_seconds",
                      "factorization_seconds",
                      "condensation_seconds",
                      "detection_seconds",
                      "contact_seconds"});
    for (std::size_t l = 0; l < levels.size(); ++l)
      {
        const auto &row = levels[l];
        table.new_row();
        table.set("level", double(l + 1));
        table.set("applied_P_over_E", row.applied_P_over_E);
        table.set("P_over_E", row.P_over_E);
        table.set("P_over_E_granular", row.granular.pressure);
        table.set("sigma_xx", row.granular.sigma[0][0]);
        table.set("sigma_yy", row.granular.sigma[1][1]);
        table.set("sigma_xy",
                  0.5 * (row.granular.sigma[0][1] + row.granular.sigma[1][0]));
        table.set("phi", row.phi);
        table.set("phi_fe", row.phi_fe);
        table.set("eps_v", -std::log(levels[0].phi / row.phi));
        table.set("K_over_E", K[l]);
        table.set("Z", row.granular.Z);
        table.set("contacts", row.granular.pairs);
        table.set("node_contacts", row.node_contacts);
        table.set("rattlers", row.granular.rattlers);
        table.set("sigma_l", row.granular.sigma_l);
        table.set("eps_l", row.granular.eps_l);
        table.set("max_penetration", row.max_penetration);
        table.set("penetration", row.penetration);
        table.set("area_change", row.max_area_change);
        table.set("newton_iterations", row.newton_iterations);
        table.set("nlgs_iterations", row.nlgs_iterations);
        table.set("nlgs_error", row.nlgs_error);
        table.set("contact_solves", row.contact_solves);
        table.set("active_set_iterations", row.active_set_iterations);
        table.set("primal_iterations", row.primal_iterations);
        table.set("active_set_factorisations", row.active_set_factorisations);
        table.set("body_factorisations", row.body_factorisations);
        table.set("granular_rejections", row.granular_rejections);
        table.set("steps", row.steps);
        table.set("cuts", row.cuts);
        table.set("mass_shifts", row.mass_shifts);
        table.set("seconds", row.seconds);
        table.set("assembly_seconds", row.assembly_seconds);
        table.set("factorization_seconds", row.factorization_seconds);
        table.set("condensation_seconds", row.condensation_seconds);
        table.set("detection_seconds", row.detection_seconds);
        table.set("contact_seconds", row.contact_seconds);
      }
    output.write_atomically("statistics.csv", table.to_string());
  }

  void
  IsotropicCompressionScene::run()
  {
    output.create();
    output.write_atomically("parameters.prm", parameters_used);
    {
      CsvTable table({"body", "x", "y", "diameter"});
      for (std::size_t b = 0; b < disks.size(); ++b)
        {
          table.new_row();
          table.set("body", double(b));
          table.set("x", disks[b].centre[0]);
          table.set("y", disks[b].centre[1]);
          table.set("diameter", disks[b].diameter);
        }
      output.write_atomically("sample.csv", table.to_string());
    }
    dealii::Timer timer;
    const auto    levels  = compress(true);
    const double  seconds = timer.wall_time();

    using namespace bulk_modulus_models;
    std::vector<double> phi, P, Z;
    for (const auto &row : levels)
      {
        phi.push_back(row.phi);
        P.push_back(row.P_over_E);
        Z.push_back(row.granular.Z);
      }
    const auto   K     = finite_difference(phi, P);
    const double phi_0 = phi.front(), Z_0 = Z.front();
    const auto   coordination = fit_coordination(phi, Z, phi_0, Z_0);
    const auto   maximum =
        fit_maximum_fraction(phi, K, model_b, phi_0, Z_0, model_k, model_alpha, fit_from);
    std::vector<double> K_high, k1_high, k2_high;
    for (std::size_t l = 0; l < levels.size(); ++l)
      if (phi[l] > fit_from && K[l] > 0)
        {
          K_high.push_back(K[l]);
          k1_high.push_back(equation_k1(phi[l], Z[l], phi_0, Z_0));
          k2_high.push_back(equation_k2(
              phi[l], model_b, maximum.phi_max, phi_0, Z_0, model_k, model_alpha));
        }
    double max_mismatch = 0, max_penetration = 0, max_area_change = 0;
    for (const auto &row : levels)
      {
        max_mismatch = std::max(
            max_mismatch, std::abs(row.granular.pressure - row.P_over_E) / row.P_over_E);
        max_penetration = std::max(max_penetration, row.max_penetration);
        max_area_change = std::max(max_area_change, row.max_area_change);
      }
    JsonSummary summary;
    // a fit that failed leaves no number rather than a NaN
    auto set_finite = [&summary](const std::string &key, const double value) {
      if (std::isfinite(value))
        summary.set(key, value);
    };
    summary.set("n_particles", n_particles);
    summary.set("friction", body_contact_parameters.friction);
    summary.set("levels", static_cast<unsigned int>(levels.size()));
    summary.set("Z0", Z_0);
    summary.set("phi0", phi_0);
    summary.set("final_P_over_E", P.back());
    summary.set("final_phi", phi.back());
    set_finite("coordination_k", coordination.k);
    set_finite("coordination_k_standard_error", coordination.k_error);
    set_finite("coordination_alpha", coordination.alpha);
    set_finite("coordination_alpha_standard_error", coordination.alpha_error);
    set_finite("coordination_fit_R2", coordination.r_squared);
    summary.set("b_used", model_b);
    summary.set("model_k", model_k);
    summary.set("model_alpha", model_alpha);
    set_finite("phi_max", maximum.phi_max);
    set_finite("phi_max_standard_error", maximum.phi_max_error);
    summary.set("fit_above_phi", fit_from);
    summary.set("coordination_fit_converged", coordination.converged);
    summary.set("phi_max_fit_converged", maximum.converged);
    summary.set("points_above_phi", static_cast<unsigned int>(K_high.size()));
    set_finite("R2_k1", r_squared(K_high, k1_high));
    set_finite("R2_k2", r_squared(K_high, k2_high));
    summary.set("max_pressure_mismatch", max_mismatch);
    summary.set("max_penetration_over_d_min", max_penetration);
    summary.set("max_area_change", max_area_change);
    summary.set("run_seconds", seconds);
    output.write_atomically("summary.json", summary.to_string());
    if (log)
      *log << "Z0 = " << Z_0 << ", phi0 = " << phi_0 << ", Z - Z0 = " << coordination.k
           << " (phi - phi0)^" << coordination.alpha
           << ", phi_max (k2) = " << maximum.phi_max << ", R^2 above phi = " << fit_from
           << ": Eq. (k1) " << r_squared(K_high, k1_high) << ", Eq. (k2) "
           << r_squared(K_high, k2_high) << ", " << seconds << " s" << std::endl;
  }
} // namespace softgrain
