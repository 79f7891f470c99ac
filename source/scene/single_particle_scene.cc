#include <softgrain/analysis/bulk_modulus_models.h>
#include <softgrain/analysis/single_particle_fit.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/parameter_helpers.h>
#include <softgrain/body/body_meshes.h>
#include <softgrain/io/csv_table.h>
#include <softgrain/io/json_summary.h>
#include <softgrain/scene/pressure_programme.h>
#include <softgrain/scene/single_particle_scene.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/timer.h>

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace softgrain
{
  void
  SingleParticleScene::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Single particle");
    prm.declare_entry(
        "Diameter", "1", Patterns::Double(1e-9, 1e9), "Disk diameter d [m].");
    prm.declare_entry("Box side over diameter",
                      "1",
                      Patterns::Double(1, 10),
                      "Initial box side / d [-]; 1 = the disk touches the four walls, "
                      "phi_p0 = pi/4.");
    prm.declare_entry(
        "Configuration",
        "box",
        Patterns::Selection("box|plates"),
        "box: four walls around the disk (the paper's test); plates: the "
        "disk between a fixed bottom plate and a top plate pushed with a "
        "force P per unit length, P/E from the pressure programme (the Hertz "
        "check).");
    prm.declare_entry("Contact refinements",
                      "0",
                      Patterns::Integer(0, 10),
                      "Extra refinements of the cells near the initial contact points "
                      "(hanging nodes are constrained) [-].");
    prm.declare_entry(
        "Contact refinement radius",
        "0.2",
        Patterns::Double(0, 1),
        "Cells whose centre is closer than this fraction of d to an initial "
        "contact point are refined, radius halved each time [-].");
    prm.declare_entry("Target solid fraction",
                      "0.9",
                      Patterns::Double(0.1, 0.999),
                      "Velocity mode: the walls close to the box of this solid fraction "
                      "(disk reference area / box area) [-].");
    prm.leave_subsection();
  }

  SingleParticleScene::SingleParticleScene(dealii::ParameterHandler &prm,
                                           std::ostream             *log_)
      : output(prm.get("Output directory"))
      , common(prm)
      , log(log_)
  {

    refinement            = common.refinement;
    const double max_dofs = common.max_dofs;
    prm.enter_subsection("Single particle");
    diameter            = prm.get_double("Diameter");
    box_ratio           = prm.get_double("Box side over diameter");
    target_phi          = prm.get_double("Target solid fraction");
    plates              = prm.get("Configuration") == "plates";
    contact_refinements = prm.get_integer("Contact refinements");
    contact_radius      = prm.get_double("Contact refinement radius");
    prm.leave_subsection();
    PressureProgramme programme;
    programme.parse(prm);
    levels = programme.levels;
    EquilibriumCriterion equilibrium;
    equilibrium.parse(prm);
    force_tolerance    = equilibrium.force_tolerance;
    position_tolerance = equilibrium.position_tolerance;
    max_steps          = equilibrium.max_steps;

    prm.enter_subsection("Refinement study");
    if (prm.get_bool("Enabled"))
      {
        const auto degrees =
            parse_unsigned_list(prm.get("Degrees"), "Refinement study/Degrees", 1, 4);
        const auto refinements = parse_unsigned_list(
            prm.get("Refinements"), "Refinement study/Refinements", 0, 10);
        for (const unsigned int k : degrees)
          for (const unsigned int r : refinements)
            study.emplace_back(k, r);
      }
    prm.leave_subsection();
    if (!study.empty() && common.wall_parameters.mode != RigidWall::Mode::velocity)
      throw InputError("Refinement study/Enabled = true needs Walls/Mode = velocity "
                       "(the study measures P/E at a fixed solid fraction)");
    if (common.wall_parameters.mode == RigidWall::Mode::velocity &&
        target_phi <= M_PI / 4 / (box_ratio * box_ratio))
      throw InputError("Single particle/Target solid fraction must exceed the initial "
                       "solid fraction pi/4 / (Box side over diameter)^2");
    auto check = [&](const unsigned int k, const unsigned int r) {
      const double dofs = ContactSceneSettings::disk_dofs(k, r);
      if (dofs > max_dofs)
        throw InputError("parameter 'Mesh/Global refinement' = " + std::to_string(r) +
                         " with degree " + std::to_string(k) +
                         " exceeds 'Mesh/Maximum DoFs'");
    };
    check(common.fe_parameters.degree, refinement);
    for (const auto &[k, r] : study)
      check(k, r);
  }

  SingleParticleScene::RunResult
  SingleParticleScene::run_case(const unsigned int k, const unsigned int level) const
  {
    dealii::Timer timer;
    RunResult     result;
    result.degree     = k;
    result.refinement = level;

    FiniteElementParameters fe = common.fe_parameters;
    fe.degree                  = k;
    DeformableBody<2> body(fe, common.law);
    body_meshes::disk(body.triangulation(), Point<2>(), 0.5 * diameter, level);
    {
      // local refinement around the points where the disk first touches the walls
      std::vector<Point<2>> touch = {Point<2>(0, -0.5 * diameter),
                                     Point<2>(0, 0.5 * diameter)};
      if (!plates)
        {
          touch.emplace_back(-0.5 * diameter, 0);
          touch.emplace_back(0.5 * diameter, 0);
        }
      double radius = contact_radius * diameter;
      for (unsigned int i = 0; i < contact_refinements; ++i, radius /= 2)
        {
          for (const auto &cell : body.triangulation().active_cell_iterators())
            for (const auto &p : touch)
              if (cell->center().distance(p) < radius)
                cell->set_refine_flag();
          body.triangulation().execute_coarsening_and_refinement();
        }
    }
    body.setup();
    result.cells        = body.triangulation().n_active_cells();
    result.dofs         = body.n_dofs();
    const double area_0 = body.current_volume(body.displacement());

    // four walls: left, right, bottom, top; inward normals; the plane n.x = s
    const double           half = 0.5 * box_ratio * diameter;
    std::vector<RigidWall> walls(4);
    const char            *names[4]      = {"left", "right", "bottom", "top"};
    const double           normals[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (unsigned int w = 0; w < 4; ++w)
      {
        walls[w].name      = names[w];
        walls[w].normal[0] = normals[w][0];
        walls[w].normal[1] = normals[w][1];
        walls[w].position  = -half;
        walls[w].mode      = common.wall_parameters.mode;
        walls[w].mass      = common.wall_parameters.mass;
        walls[w].friction  = common.wall_parameters.friction;
        walls[w].speed     = common.wall_parameters.speed;
        // velocity mode: close to the box whose area is A_0 / target_phi
        walls[w].target = -0.5 * std::sqrt(area_0 / target_phi);
      }
    if (plates)
      {
        // side walls out of reach, bottom fixed, top pushed with force P per unit length
        walls[0].position = walls[1].position = -10 * diameter;
        walls[0].mode = walls[1].mode = walls[2].mode = RigidWall::Mode::fixed;
        walls[2].position = walls[3].position = -0.5 * diameter;
        walls[3].mode                         = RigidWall::Mode::pressure;
      }
    auto width = [&]() {
      return -(walls[0].position + walls[1].position);
    };
    auto height = [&]() {
      return -(walls[2].position + walls[3].position);
    };
    auto set_lengths = [&]() {
      if (plates)
        {
          for (auto &wall : walls)
            wall.length = 1.0; // force = "pressure" x 1: P per unit length
          return;
        }
      walls[0].length = walls[1].length = height();
      walls[2].length = walls[3].length = width();
    };
    set_lengths();
    result.phi_0 = area_0 / (width() * height());

    MoreauJeanIntegrator integrator(body,
                                    walls,
                                    common.time_parameters,
                                    common.contact_parameters,
                                    common.linear_parameters,
                                    diameter);
    const double         E = common.law.youngs_modulus();

    const bool pressure_mode = common.wall_parameters.mode == RigidWall::Mode::pressure;
    const std::vector<double> programme =
        pressure_mode ? levels : std::vector<double>{0.0};
    double h = common.time_parameters.time_step;
    // largest step that has not failed: the compressive geometric stiffness grows with
    // P, so a step that once failed is not tried again (no cut-regrow cycles)
    double h_cap = common.time_parameters.max_time_step;
    for (std::size_t l = 0; l < programme.size(); ++l)
      {
        dealii::Timer level_timer;
        LevelResult   row;
        row.applied_P_over_E = programme[l];
        // a large jump of P is applied in stages of at most a factor 1.5, each held to
        // equilibrium (not recorded): light walls thrown at the body by a sudden load
        // make the step fail
        const double previous_level = l == 0 ? programme[0] : programme[l - 1];
        double       stage          = previous_level;
        do
          {
            stage = pressure_mode ? std::min(programme[l], 1.5 * stage) : 0.0;
            for (auto &wall : walls)
              wall.pressure = stage * E;
            double previous_force = -1;
            bool   equilibrium    = false;
            while (!equilibrium)
              {
                if (row.steps >= max_steps)
                  throw SolverFailure("level " + std::to_string(l + 1) +
                                      " (P/E = " + std::to_string(programme[l]) +
                                      ") not in equilibrium after " +
                                      std::to_string(max_steps) + " steps");
                std::vector<double> before(4);
                for (unsigned int w = 0; w < 4; ++w)
                  before[w] = walls[w].position;
                const auto report = integrator.step(h);
                if (!report.converged)
                  {
                    ++row.cuts;
                    if (log)
                      *log << "    cut: step of " << h << " s failed (" << report.failure
                           << "); retrying with " << h / 2 << " s" << std::endl;
                    h_cap = std::min(h_cap, 0.75 * h);
                    h /= 2;
                    if (h < common.time_parameters.min_time_step)
                      throw SolverFailure("time step below the minimum at level " +
                                          std::to_string(l + 1) + ": " + report.failure);
                    continue;
                  }
                ++row.steps;
                row.newton_iterations += report.newton_iterations;
                row.nlgs_iterations += report.nlgs_iterations;
                row.contact_seconds += report.contact_seconds;
                row.contact_solves += report.contact_solves;
                row.nlgs_error = report.nlgs_error;
                row.J_min      = report.min_J;
                row.J_max      = report.max_J;
                row.max_penetration =
                    std::max(row.max_penetration, report.max_penetration / diameter);
                set_lengths();
                h = std::min(h_cap, 1.5 * h);

                // equilibrium: walls at rest and, in pressure mode, forces balanced
                double moved = 0, imbalance = 0, force = 0;
                for (unsigned int w = 0; w < 4; ++w)
                  {
                    moved = std::max(moved,
                                     std::abs(walls[w].position - before[w]) / diameter);
                    force += integrator.wall_contact_force(w) / walls[w].length / 4;
                    if (walls[w].mode == RigidWall::Mode::pressure)
                      imbalance = std::max(imbalance,
                                           std::abs(integrator.wall_contact_force(w) -
                                                    walls[w].applied_force()) /
                                               walls[w].applied_force());
                  }
                if (!pressure_mode)
                  {
                    imbalance =
                        previous_force > 0 ? std::abs(force - previous_force) / force : 1;
                    previous_force = force;
                  }
                equilibrium = moved <= position_tolerance && imbalance <= force_tolerance;
              }
          }
        while (stage < programme[l]);
        double force = 0;
        for (unsigned int w = 0; w < 4; ++w)
          force += integrator.wall_contact_force(w) / walls[w].length / 4;
        row.P_over_E    = force / E;
        const double A  = body.current_volume(body.displacement());
        row.phi         = A / (width() * height());
        row.area_change = (A - area_0) / area_0;
        row.seconds     = level_timer.wall_time();
        for (unsigned int a = 0; a < integrator.nodes().size(); ++a)
          row.shape.push_back(integrator.node_position(a));
        result.levels.push_back(row);
        if (log)
          {
            const double elapsed = timer.wall_time();
            *log << "  level " << std::setw(3) << l + 1 << "/" << programme.size()
                 << "  P/E " << std::setw(10) << std::setprecision(4) << row.P_over_E
                 << "  phi " << std::setw(8) << std::setprecision(6) << row.phi
                 << "  steps " << std::setw(3) << row.steps << "  newton " << std::setw(4)
                 << row.newton_iterations << "  nlgs " << std::setw(6)
                 << row.nlgs_iterations << "  J [" << std::setprecision(4) << row.J_min
                 << ", " << row.J_max << "]  elapsed " << std::setprecision(3) << elapsed
                 << " s  remaining ~" << elapsed / (l + 1) * (programme.size() - l - 1)
                 << " s" << std::endl;
          }
      }
    if (plates)
      {
        // contact half-width from the second moment of the nodal contact forces on each
        // plate (a Hertz pressure has sum x^2 f / sum f = a^2 / 4), and the approach
        double a_sqr = 0;
        for (const unsigned int w : {2u, 3u})
          {
            double f = 0, fx = 0, fxx = 0;
            for (const auto &contact : integrator.contacts())
              if (contact.wall == static_cast<int>(w))
                {
                  const double x = integrator.node_position(contact.node)[0];
                  f += contact.r(0);
                  fx += contact.r(0) * x;
                  fxx += contact.r(0) * x * x;
                }
            if (f > 0)
              a_sqr += 0.5 * 4.0 * (fxx / f - (fx / f) * (fx / f));
          }
        result.hertz_half_width = std::sqrt(a_sqr);
        result.approach         = diameter - height();
        result.contact_nodes    = integrator.contacts().size();
      }
    result.total_seconds = timer.wall_time();
    return result;
  }

  void
  SingleParticleScene::run()
  {
    output.create();
    if (!study.empty())
      {
        std::vector<RunResult> runs;
        for (std::size_t i = 0; i < study.size(); ++i)
          {
            if (log)
              *log << "[" << i + 1 << "/" << study.size() << "] k=" << study[i].first
                   << " refinement=" << study[i].second << std::endl;
            runs.push_back(run_case(study[i].first, study[i].second));
          }
        // error against the finest case (highest k, then highest refinement)
        const auto &finest =
            *std::max_element(runs.begin(), runs.end(), [](auto &a, auto &b) {
              return a.dofs < b.dofs;
            });
        const double reference = finest.levels.back().P_over_E;
        CsvTable     table({"degree",
                            "refinement",
                            "cells",
                            "dofs",
                            "error_L2",
                            "error_H1",
                            "error_quantity",
                            "P_over_E",
                            "phi",
                            "newton_iterations",
                            "assembly_seconds",
                            "solve_seconds",
                            "total_seconds"});
        for (const auto &run : runs)
          {
            unsigned int newton = 0;
            for (const auto &row : run.levels)
              newton += row.newton_iterations;
            table.new_row();
            table.set("degree", run.degree);
            table.set("refinement", run.refinement);
            table.set("cells", run.cells);
            table.set("dofs", double(run.dofs));
            if (&run != &finest) // the reference itself has no error to show
              table.set("error_quantity",
                        std::abs(run.levels.back().P_over_E - reference) / reference);
            table.set("P_over_E", run.levels.back().P_over_E);
            table.set("phi", run.levels.back().phi);
            table.set("newton_iterations", newton);
            // assembly_seconds / solve_seconds stay empty: the integrator does not split
            // its time that way (total_seconds is measured)
            table.set("total_seconds", run.total_seconds);
          }
        output.write_atomically("convergence.csv", table.to_string());
        JsonSummary summary;
        summary.set("reference_P_over_E", reference);
        summary.set("reference_degree", finest.degree);
        summary.set("reference_refinement", finest.refinement);
        summary.set("target_solid_fraction", target_phi);
        output.write_atomically("summary.json", summary.to_string());
        return;
      }

    const RunResult     run = run_case(common.fe_parameters.degree, refinement);
    std::vector<double> level_phi, level_P;
    for (const auto &row : run.levels)
      {
        level_phi.push_back(row.phi);
        level_P.push_back(row.P_over_E);
      }
    const auto          K = bulk_modulus_models::finite_difference(level_phi, level_P);
    CsvTable            table({"level",
                               "applied_P_over_E",
                               "P_over_E",
                               "phi",
                               "eps_v",
                               "K_over_E",
                               "J_min",
                               "J_max",
                               "area_change",
                               "max_penetration_over_d",
                               "newton_iterations",
                               "nlgs_iterations",
                               "nlgs_error",
                               "steps",
                               "cuts",
                               "seconds"});
    CsvTable            shapes({"level", "node", "x", "y"});
    std::vector<double> phi, P;
    for (std::size_t l = 0; l < run.levels.size(); ++l)
      {
        const auto &row = run.levels[l];
        table.new_row();
        table.set("level", double(l + 1));
        table.set("applied_P_over_E", row.applied_P_over_E);
        table.set("P_over_E", row.P_over_E);
        table.set("phi", row.phi);
        table.set("eps_v", -std::log(run.phi_0 / row.phi));
        table.set("K_over_E", K[l]);
        table.set("J_min", row.J_min);
        table.set("J_max", row.J_max);
        table.set("area_change", row.area_change);
        table.set("max_penetration_over_d", row.max_penetration);
        table.set("newton_iterations", row.newton_iterations);
        table.set("nlgs_iterations", row.nlgs_iterations);
        table.set("nlgs_error", row.nlgs_error);
        table.set("steps", row.steps);
        table.set("cuts", row.cuts);
        table.set("seconds", row.seconds);
        for (std::size_t a = 0; a < row.shape.size(); ++a)
          {
            shapes.new_row();
            shapes.set("level", double(l + 1));
            shapes.set("node", double(a));
            shapes.set("x", row.shape[a][0]);
            shapes.set("y", row.shape[a][1]);
          }
        phi.push_back(row.phi);
        P.push_back(row.P_over_E);
      }
    output.write_atomically("statistics.csv", table.to_string());
    output.write_atomically("shapes.csv", shapes.to_string());

    JsonSummary summary;
    summary.set("phi_p0", run.phi_0);
    summary.set("levels", static_cast<unsigned int>(run.levels.size()));
    summary.set("final_P_over_E", run.levels.back().P_over_E);
    summary.set("final_phi", run.levels.back().phi);
    if (common.wall_parameters.mode == RigidWall::Mode::pressure && phi.size() >= 3 &&
        !plates)
      {
        const auto fit = fit_single_particle_law(phi, P, run.phi_0);
        summary.set("b", fit.b);
        summary.set("b_standard_error", fit.b_error);
        summary.set("phi_pmax", fit.phi_max);
        summary.set("phi_pmax_standard_error", fit.phi_max_error);
        summary.set("fit_R2", fit.r_squared);
        summary.set("fit_converged", fit.converged);
        if (log)
          *log << "fit: b = " << fit.b << " +- " << fit.b_error
               << ", phi_pmax = " << fit.phi_max << " +- " << fit.phi_max_error
               << ", R^2 = " << fit.r_squared << std::endl;
      }
    double       max_penetration = 0, max_area_change = 0;
    unsigned int cuts = 0;
    for (const auto &row : run.levels)
      {
        max_penetration = std::max(max_penetration, row.max_penetration);
        max_area_change = std::max(max_area_change, std::abs(row.area_change));
        cuts += row.cuts;
      }
    if (plates)
      {
        // Hertz (plane strain cylinder): a^2 = 4 P R / (pi E*), E* = E / (1 - nu^2);
        // approach delta = 2 P (1 - nu^2) / (pi E) (2 ln(4 R / a) - 1)
        const double E = common.law.youngs_modulus(),
                     P = run.levels.back().applied_P_over_E * E;
        const double nu =
            (3 * common.law.bulk_modulus() - 2 * common.law.shear_modulus()) /
            (2 * (3 * common.law.bulk_modulus() + common.law.shear_modulus()));
        const double R = 0.5 * diameter, E_star = E / (1 - nu * nu);
        const double a_exact = std::sqrt(4 * P * R / (M_PI * E_star));
        const double delta_exact =
            2 * P * (1 - nu * nu) / (M_PI * E) * (2 * std::log(4 * R / a_exact) - 1);
        summary.set("hertz_half_width", run.hertz_half_width);
        summary.set("hertz_half_width_exact", a_exact);
        summary.set("hertz_half_width_error",
                    std::abs(run.hertz_half_width - a_exact) / a_exact);
        summary.set("hertz_a_over_R", run.hertz_half_width / R);
        summary.set("hertz_contact_nodes", static_cast<long>(run.contact_nodes));
        summary.set("approach", run.approach);
        summary.set("approach_formula", delta_exact);
        summary.set("approach_error", std::abs(run.approach - delta_exact) / delta_exact);
        if (log)
          *log << "Hertz: a = " << run.hertz_half_width << " (exact " << a_exact
               << "), approach = " << run.approach << " (formula " << delta_exact << "), "
               << run.contact_nodes << " contact nodes" << std::endl;
      }
    summary.set("max_penetration_over_d", max_penetration);
    summary.set("max_area_change", max_area_change);
    summary.set("step_cuts", cuts);
    summary.set("degree", run.degree);
    summary.set("refinement", run.refinement);
    summary.set("dofs", static_cast<long>(run.dofs));
    summary.set("kappa_over_mu", common.law.bulk_modulus() / common.law.shear_modulus());
    summary.set("total_seconds", run.total_seconds);
    output.write_atomically("summary.json", summary.to_string());
  }
} // namespace softgrain
