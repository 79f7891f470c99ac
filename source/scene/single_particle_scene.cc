#include <softgrain/analysis/bulk_modulus_models.h>
#include <softgrain/analysis/contact_edge.h>
#include <softgrain/analysis/granular_stress.h>
#include <softgrain/analysis/hertz_pressure.h>
#include <softgrain/analysis/richardson_extrapolation.h>
#include <softgrain/analysis/single_particle_fit.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/interruption.h>
#include <softgrain/body/body_meshes.h>
#include <softgrain/io/checkpoint_file.h>
#include <softgrain/io/csv_table.h>
#include <softgrain/io/json_summary.h>
#include <softgrain/io/row_table.h>
#include <softgrain/io/state_archive.h>
#include <softgrain/scene/single_particle_scene.h>

#include <deal.II/base/timer.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

namespace softgrain
{
  void
  SingleParticleScene::Parameters::declare(dealii::ParameterHandler &prm)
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
                      "(hanging nodes are constrained); with a Contact edge angle, of "
                      "the cells at the 8 contact-edge vertices instead [-].");
    prm.declare_entry(
        "Contact refinement radius",
        "0.2",
        Patterns::Double(0, 1),
        "Cells whose centre is closer than this fraction of d to an initial "
        "contact point are refined, radius halved each time [-].");
    prm.declare_entry(
        "Contact edge angle",
        "0",
        Patterns::Double(0, 40),
        "0: the disk is deal.II's 5-cell hyper_ball. > 0: a 21-cell coarse mesh with "
        "boundary vertices at this reference angle on either side of each wall's "
        "touching point, kept on every refinement: set it to the angle where the "
        "contact ends (summary.json / convergence.csv: contact_edge_angle) and the "
        "edge's singularity sits at a vertex, so that the wall force converges "
        "steadily instead of jumping as the edge passes from node to node [degrees].");
    prm.declare_entry(
        "Study refines",
        "global",
        Patterns::Selection("global|contact edges"),
        "What the Refinement study/Refinements count. global: global refinements of "
        "the coarse mesh. contact edges: layers of refinement of the cells at the 8 "
        "contact-edge vertices (a geometric mesh towards the edges' singularities), on "
        "the mesh of Mesh/Global refinement; needs a Contact edge angle.");
    prm.declare_entry("Target solid fraction",
                      "0.9",
                      Patterns::Double(0.1, 0.999),
                      "Velocity mode: the walls close to the box of this solid fraction "
                      "(disk reference area / box area) [-].");
    prm.leave_subsection();
  }

  void
  SingleParticleScene::Parameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Single particle");
    diameter            = prm.get_double("Diameter");
    box_ratio           = prm.get_double("Box side over diameter");
    target_phi          = prm.get_double("Target solid fraction");
    plates              = prm.get("Configuration") == "plates";
    contact_refinements = prm.get_integer("Contact refinements");
    contact_radius      = prm.get_double("Contact refinement radius");
    edge_angle          = prm.get_double("Contact edge angle") * M_PI / 180;
    study_refines_edges = prm.get("Study refines") == "contact edges";
    prm.leave_subsection();
  }

  SingleParticleScene::SingleParticleScene(dealii::ParameterHandler &prm,
                                           std::ostream             *log_)
      : output(OutputParameters::parsed(prm))
      , common(prm)
      , log(log_)
  {
    particle.parse(prm);
    study.parse(prm);
    threads.parse(prm);
    const RigidWall::Mode mode = common.walls.mode;
    if (study.enabled() && mode != RigidWall::Mode::velocity)
      throw InputError("Refinement study/Enabled = true needs Walls/Mode = velocity "
                       "(the study measures P/E at a fixed solid fraction)");
    if (mode == RigidWall::Mode::velocity &&
        particle.target_phi <= M_PI / 4 / (particle.box_ratio * particle.box_ratio))
      throw InputError("Single particle/Target solid fraction must exceed the initial "
                       "solid fraction pi/4 / (Box side over diameter)^2");
    if (particle.plates && mode != RigidWall::Mode::pressure)
      throw InputError("Single particle/Configuration = plates needs Walls/Mode = "
                       "pressure (the top plate is pushed with P from the programme)");
    // its tractions and contact edge are measured per boundary node
    if (common.contact_discretisation.points_to_curve())
      throw InputError("Contact discretisation/Method = points to curve is for "
                       "assemblies; the single particle takes node to segment or mortar");
    if (particle.edge_angle > 0 && particle.edge_angle < 2 * M_PI / 180)
      throw InputError("Single particle/Contact edge angle must be 0 (no fitted edge) "
                       "or at least 2 degrees");
    if (particle.study_refines_edges && !(particle.edge_angle > 0))
      throw InputError("Single particle/Study refines = contact edges needs a Single "
                       "particle/Contact edge angle > 0");
    // the edge-fitted coarse mesh has 21 cells against the hyper_ball's 5
    const double cells_ratio = particle.edge_angle > 0 ? 21.0 / 5.0 : 1.0;
    auto         check       = [&](const unsigned int k, const unsigned int r) {
      if (cells_ratio *
              MeshParameters::disk_dofs(k, r, common.mesh.boundary_refinements) >
          common.mesh.max_dofs)
        throw InputError("parameter 'Mesh/Global refinement' = " + std::to_string(r) +
                         " with degree " + std::to_string(k) +
                         " exceeds 'Mesh/Maximum DoFs'");
      common.mesh.check_disk_carries_contact(k, r, particle.edge_angle > 0 ? 12 : 4);
    };
    check(common.finite_element.degree, common.mesh.refinement);
    for (const auto &[k, r] : study.cases)
      check(k, particle.study_refines_edges ? common.mesh.refinement : r);
  }

  std::unique_ptr<DeformableBody<2>>
  SingleParticleScene::make_disk(const unsigned int           k,
                                 const unsigned int           level,
                                 const unsigned int           local,
                                 const NeoHookeanPlaneStrain &law) const
  {
    const double            d  = particle.diameter;
    FiniteElementParameters fe = common.finite_element;
    fe.degree                  = k;
    auto body                  = std::make_unique<DeformableBody<2>>(fe, law);
    if (particle.edge_angle > 0)
      {
        body_meshes::disk_with_edges(
            body->triangulation(), Point<2>(), 0.5 * d, particle.edge_angle, level);
        // a geometric mesh towards the edges' singularities: the cells at the 8 edge
        // vertices refined again and again
        std::vector<Point<2>> edges;
        for (unsigned int w = 0; w < 4; ++w)
          for (const int side : {-1, 1})
            {
              const double angle = w * M_PI / 2 + side * particle.edge_angle;
              edges.emplace_back(0.5 * d * std::cos(angle), 0.5 * d * std::sin(angle));
            }
        for (unsigned int i = 0; i < local; ++i)
          {
            for (const auto &cell : body->triangulation().active_cell_iterators())
              for (const unsigned int v : cell->vertex_indices())
                for (const auto &p : edges)
                  if (cell->vertex(v).distance(p) < 1e-10 * d)
                    cell->set_refine_flag();
            body->triangulation().execute_coarsening_and_refinement();
          }
        body_meshes::refine_boundary_layer(body->triangulation(),
                                           common.mesh.boundary_refinements);
        body->setup();
        return body;
      }
    body_meshes::disk(body->triangulation(), Point<2>(), 0.5 * d, level);
    // local refinement around the points where the disk first touches the walls
    std::vector<Point<2>> touch = {Point<2>(0, -0.5 * d), Point<2>(0, 0.5 * d)};
    if (!particle.plates)
      {
        touch.emplace_back(-0.5 * d, 0);
        touch.emplace_back(0.5 * d, 0);
      }
    double radius = particle.contact_radius * d;
    for (unsigned int i = 0; i < local; ++i, radius /= 2)
      {
        for (const auto &cell : body->triangulation().active_cell_iterators())
          for (const auto &p : touch)
            if (cell->center().distance(p) < radius)
              cell->set_refine_flag();
        body->triangulation().execute_coarsening_and_refinement();
      }
    body_meshes::refine_boundary_layer(body->triangulation(),
                                       common.mesh.boundary_refinements);
    body->setup();
    return body;
  }

  namespace
  {
    /// The contact pressure on the bottom plate (wall 2) against Hertz's
    /// (analysis/hertz_pressure). Its nodal tractions are r_a / (h w_a) per reference
    /// length: the mortar multiplier, or for node-to-segment the nodal forces over
    /// their lumped lengths. A plate without force gives the error 1.
    HertzPressure
    bottom_plate_pressure(const MoreauJeanIntegrator &integrator,
                          const double                P,
                          const double                a)
    {
      const BoundaryCurve &curve = integrator.boundary_curve();
      std::vector<double>  traction(curve.n_nodes(), 0);
      double               f = 0, fx = 0;
      for (const auto &contact : integrator.contacts())
        if (contact.wall == 2)
          {
            traction[contact.node] =
                contact.force(0) /
                (contact.weight > 0 ? contact.weight : curve.weight(contact.node));
            f += contact.force(0);
            fx += contact.force(0) * integrator.node_position(contact.node)[0];
          }
      if (!(f > 0))
        return HertzPressure();
      std::vector<Point<2>> x(curve.n_nodes());
      for (unsigned int n = 0; n < x.size(); ++n)
        x[n] = integrator.node_position(n);
      return hertz_pressure(curve, x, traction, fx / f, P, a);
    }

    /// contact_edge_angle (analysis/contact_edge) of the disk against the box
    double
    contact_edge_angle(const MoreauJeanIntegrator &integrator, const BoxWalls &walls)
    {
      const BoundaryCurve  &curve = integrator.boundary_curve();
      std::vector<Point<2>> x(curve.n_nodes());
      for (unsigned int a = 0; a < x.size(); ++a)
        x[a] = integrator.node_position(a);
      std::vector<unsigned int> loaded(curve.n_nodes(), 0);
      for (const auto &contact : integrator.contacts())
        if (contact.wall >= 0 && contact.force(0) > 0)
          loaded[contact.node] |= 1u << contact.wall;
      return softgrain::contact_edge_angle(curve, x, walls.walls(), loaded);
    }
  } // namespace

  SingleParticleScene::RunResult
  SingleParticleScene::run_case(const unsigned int                            k,
                                const unsigned int                            level,
                                LevelOutput                                  *files,
                                const std::function<void(const RunResult &)> &after_level,
                                const CaseCheckpoints *checkpoints) const
  {
    threads.apply();
    dealii::Timer timer;
    RunResult     result;
    result.degree     = k;
    result.refinement = level;
    const double d    = particle.diameter;

    const NeoHookeanPlaneStrain law =
        NeoHookeanPlaneStrain::from_parameters(common.material);
    const auto         disk = particle.study_refines_edges
                                  ? make_disk(k, common.mesh.refinement, level, law)
                                  : make_disk(k, level, particle.contact_refinements, law);
    DeformableBody<2> &body = *disk;
    result.cells            = body.triangulation().n_active_cells();
    result.dofs             = body.n_dofs();
    const double area_0     = body.current_volume(body.displacement());

    const double half = 0.5 * particle.box_ratio * d;
    BoxWalls     walls(common.walls, -half, half, -half, half);
    for (auto &wall : walls.walls())
      // velocity mode: close to the box whose area is A_0 / target_phi
      wall.target = -0.5 * std::sqrt(area_0 / particle.target_phi);
    if (particle.plates)
      {
        // side walls out of reach, bottom fixed, top pushed with force P per unit length
        auto &w       = walls.walls();
        w[0].position = w[1].position = -10 * d;
        w[0].mode = w[1].mode = w[2].mode = RigidWall::Mode::fixed;
        w[2].position = w[3].position = -0.5 * d;
        w[3].mode                     = RigidWall::Mode::pressure;
        walls.use_unit_lengths();
      }
    result.phi_0 = area_0 / (walls.width() * walls.height());

    MoreauJeanIntegrator integrator(body,
                                    walls.walls(),
                                    common.material.density,
                                    common.time_integration,
                                    common.contact_solver,
                                    d,
                                    common.contact_discretisation);
    integrator.record_contact_problems(recorder.get());
    const double       E            = law.youngs_modulus();
    const unsigned int n_wall       = 3; // rattler: fewer loaded contacts (frictionless)
    const auto         granular_now = [&]() {
      GranularState state = granular_state(contact_forces(integrator),
                                           {body.current_centroid(body.displacement())},
                                           {0.5 * d},
                                           walls.width() * walls.height(),
                                           d,
                                           n_wall);
      state.pressure /= E;
      return state;
    };
    // pressure mode: the programme; displacement control: one level at the target
    const std::vector<double> programme =
        walls.pressure_controlled() ? common.programme.levels : std::vector<double>{0.0};
    TimeStepController time_steps(common.time_steps);
    LevelRunner        runner(integrator,
                       walls,
                       common.equilibrium,
                       time_steps,
                       E,
                       d,
                       granular_now,
                       common.output.progress_interval,
                       log);
    // a resumed case: everything as it stood at the checkpoint
    unsigned int first_level    = 0;
    double       seconds_before = 0;
    if (checkpoints && !checkpoints->resume_from.empty())
      {
        try
          {
            std::istringstream              in(checkpoints->resume_from);
            boost::archive::binary_iarchive ar(in, state_archive_flags);
            bool                            had_files = false;
            ar &first_level &result &integrator &time_steps &runner &had_files;
            if (had_files != (files != nullptr) || first_level > programme.size() ||
                result.levels.size() != first_level)
              throw InputError("the checkpoint in '" + output.path() +
                               "' does not fit the scene");
            if (files)
              ar &*files;
          }
        catch (const boost::archive::archive_exception &e)
          {
            throw InputError("the checkpoint in '" + output.path() +
                             "' cannot be read: " + e.what());
          }
        seconds_before = result.total_seconds;
        if (log)
          *log << "resuming at level " << first_level + 1
               << (runner.in_level() ? " (in the middle of it)" : "") << " after "
               << seconds_before << " s of the case" << std::endl;
      }
    const auto save = [&](const unsigned int next) {
      std::ostringstream out;
      {
        boost::archive::binary_oarchive ar(out, state_archive_flags);
        result.total_seconds = seconds_before + timer.wall_time();
        const bool has_files = files != nullptr;
        ar << next << result << integrator << time_steps << runner << has_files;
        if (files)
          ar << *files;
      }
      checkpoints->write(out.str());
    };
    CheckpointSchedule schedule(checkpoints ? checkpoints->interval : 0);
    unsigned int       current_level = first_level;
    const auto         between_steps = [&]() {
      if (!checkpoints)
        return;
      if (!schedule.due())
        return;
      save(current_level);
      schedule.written();
    };
    for (std::size_t l = first_level; l < programme.size(); ++l)
      {
        current_level = l;
        if (recorder)
          recorder->set_level(l + 1);
        dealii::Timer level_timer;
        LevelResult   row;
        row.applied_P_over_E = programme[l];
        row.run              = runner.run(
            l, l == 0 ? programme[0] : programme[l - 1], programme[l], between_steps);
        row.max_penetration = row.run.max_penetration / d;
        row.P_over_E    = walls.contact_pressure(integrator.wall_contact_forces()) / E;
        const double A  = body.current_volume(body.displacement());
        row.phi         = A / (walls.width() * walls.height());
        row.area_change = (A - area_0) / area_0;
        row.seconds     = level_timer.wall_time();
        for (unsigned int a = 0; a < integrator.nodes().size(); ++a)
          row.shape.push_back(integrator.node_position(a));
        result.levels.push_back(row);
        if (files)
          files->write_vtu(l + 1, {&body});
        if (after_level)
          {
            result.total_seconds = seconds_before + timer.wall_time();
            after_level(result);
          }
        if (checkpoints)
          {
            save(l + 1);
            schedule.written();
          }
        if (log)
          {
            const double elapsed = seconds_before + timer.wall_time();
            *log << "  level " << std::setw(3) << l + 1 << "/" << programme.size()
                 << "  P/E " << std::setw(10) << std::setprecision(4) << row.P_over_E
                 << "  phi " << std::setw(8) << std::setprecision(6) << row.phi
                 << "  steps " << std::setw(3) << row.run.steps << "  newton "
                 << std::setw(4) << row.run.newton_iterations << "  nlgs " << std::setw(6)
                 << row.run.nlgs_sweeps << "  J [" << std::setprecision(4)
                 << row.run.last.min_J << ", " << row.run.last.max_J << "]  elapsed "
                 << std::setprecision(3) << elapsed << " s  remaining ~"
                 << elapsed / (l + 1) * (programme.size() - l - 1) << " s" << std::endl;
          }
      }
    if (particle.plates)
      {
        result.approach       = d - walls.height();
        result.contact_nodes  = integrator.contacts().size();
        const double        P = programme.back() * E;
        const HertzPressure pressure =
            bottom_plate_pressure(integrator, P, hertz_half_width(law, P, 0.5 * d));
        result.hertz_pressure_error = pressure.error;
        result.hertz_half_width     = pressure.half_width;
        result.hertz_profile        = pressure.profile;
      }
    else
      result.contact_edge_angle = contact_edge_angle(integrator, walls);
    result.total_seconds = seconds_before + timer.wall_time();
    return result;
  }

  void
  SingleParticleScene::write_checkpoint(const unsigned int            current,
                                        const std::vector<RunResult> &done,
                                        const std::string            &case_state) const
  {
    std::ostringstream out;
    {
      boost::archive::binary_oarchive ar(out, state_archive_flags);
      const std::string               fingerprint =
          CheckpointFile::parameters_key(common.parameters_text);
      ar << fingerprint << current << done << case_state;
    }
    CheckpointFile::write(output, out.str());
  }

  void
  SingleParticleScene::run_cases(const unsigned int     first_case,
                                 std::vector<RunResult> runs,
                                 const std::string     &case_state) const
  {
    const bool      keep = common.output.checkpoints;
    CaseCheckpoints checkpoints;
    checkpoints.interval    = common.output.checkpoint_interval;
    checkpoints.resume_from = case_state;
    unsigned int current    = first_case;
    checkpoints.write       = [&](const std::string &state) {
      write_checkpoint(current, runs, state);
    };
    try
      {
        if (!study.enabled())
          {
            // the results so far after every level: a run that fails at a level keeps
            // the levels before it (summary.json says how many)
            LevelOutput     files(output);
            const RunResult run = run_case(
                common.finite_element.degree,
                common.mesh.refinement,
                common.output.write_vtu ? &files : nullptr,
                [this](const RunResult &so_far) {
                  write_results(so_far, false);
                },
                keep ? &checkpoints : nullptr);
            // with the end's contact-edge estimate, and the fit logged
            write_results(run, true);
            return;
          }
        for (std::size_t i = first_case; i < study.cases.size(); ++i)
          {
            current           = i;
            const auto [k, r] = study.cases[i];
            if (log)
              *log << "[" << i + 1 << "/" << study.cases.size() << "] k=" << k
                   << " refinement=" << r << std::endl;
            runs.push_back(run_case(k, r, nullptr, {}, keep ? &checkpoints : nullptr));
            checkpoints.resume_from.clear();
            if (keep)
              write_checkpoint(i + 1, runs, "");
          }
        write_study(runs);
      }
    catch (Interrupted &stop)
      {
        if (keep)
          stop.resume_folder = output.path();
        throw;
      }
  }

  void
  SingleParticleScene::write_study(const std::vector<RunResult> &runs) const
  {
    const auto &finest =
        *std::max_element(runs.begin(), runs.end(), [](auto &a, auto &b) {
          return a.dofs < b.dofs;
        });
    // per degree, from its three finest consecutive refinements: the observed order and
    // the limit; the error is taken against the limit of the highest degree that has
    // one, else against the finest case (the most DoFs)
    std::map<unsigned int, std::map<unsigned int, double>> by_degree;
    for (const auto &run : runs)
      by_degree[run.degree][run.refinement] = run.levels.back().P_over_E;
    std::map<unsigned int, RichardsonExtrapolation> limits;
    for (auto &[k, P] : by_degree)
      {
        const unsigned int r = P.rbegin()->first;
        if (r >= 2 && P.count(r - 1) && P.count(r - 2))
          if (const auto e = richardson_extrapolation(P[r - 2], P[r - 1], P[r]))
            limits[k] = *e;
      }
    const bool   extrapolated = !limits.empty();
    const double reference =
        extrapolated ? limits.rbegin()->second.limit : finest.levels.back().P_over_E;
    CsvTable table =
        RefinementStudy::convergence_table({"P_over_E", "phi", "contact_edge_angle"});
    for (const auto &run : runs)
      {
        unsigned int newton = 0;
        for (const auto &row : run.levels)
          newton += row.run.newton_iterations;
        table.new_row();
        table.set("degree", run.degree);
        table.set("refinement", run.refinement);
        table.set("cells", run.cells);
        table.set("dofs", double(run.dofs));
        if (extrapolated || &run != &finest) // the finest case has no error to show
          table.set("error_quantity",
                    std::abs(run.levels.back().P_over_E - reference) / reference);
        table.set("P_over_E", run.levels.back().P_over_E);
        table.set("phi", run.levels.back().phi);
        table.set("contact_edge_angle", run.contact_edge_angle * 180 / M_PI);
        table.set("newton_iterations", newton);
        // assembly_seconds / solve_seconds stay empty: the integrator does not split
        // its time that way (total_seconds is measured)
        table.set("total_seconds", run.total_seconds);
      }
    output.write_atomically("convergence.csv", table.to_string());
    JsonSummary summary;
    summary.set("reference_P_over_E", reference);
    summary.set("reference", extrapolated ? "extrapolated" : "finest case");
    summary.set("reference_degree",
                extrapolated ? limits.rbegin()->first : finest.degree);
    if (!extrapolated)
      summary.set("reference_refinement", finest.refinement);
    for (const auto &[k, e] : limits)
      {
        summary.set("extrapolated_P_over_E_k" + std::to_string(k), e.limit);
        summary.set("observed_order_k" + std::to_string(k), e.order);
      }
    summary.set("target_solid_fraction", particle.target_phi);
    output.write_atomically("summary.json", summary.to_string());
  }

  void
  SingleParticleScene::record_contact_problems(
      const ContactProblemRecorder::Settings &settings)
  {
    const bool        pressure = common.walls.mode == RigidWall::Mode::pressure;
    const std::size_t n_levels = pressure ? common.programme.levels.size() : 1;
    if (settings.from_level > n_levels)
      throw InputError(
          "--from-level " + std::to_string(settings.from_level) + ": the " +
          (pressure ? "pressure programme" : "displacement-controlled case") + " has " +
          std::to_string(n_levels) + " level" + (n_levels == 1 ? "" : "s"));
    recording = settings;
  }

  void
  SingleParticleScene::run()
  {
    output.create();
    output.write_atomically("parameters.prm", common.parameters_text);
    if (recording.every > 0)
      recorder = std::make_unique<ContactProblemRecorder>(output, recording);
    run_cases(0, {}, "");
  }

  void
  SingleParticleScene::resume()
  {
    output.reopen();
    if (recording.every > 0)
      recorder = std::make_unique<ContactProblemRecorder>(output, recording);
    const auto loaded = CheckpointFile::read_newest(output.path());
    if (log)
      {
        for (const auto &why : loaded.rejected)
          *log << "not used: " << why << std::endl;
        *log << "resuming from " << loaded.file << std::endl;
      }
    std::string            case_state;
    unsigned int           current = 0;
    std::vector<RunResult> done;
    try
      {
        std::istringstream              in(loaded.payload);
        boost::archive::binary_iarchive ar(in, state_archive_flags);
        std::string                     fingerprint;
        ar >> fingerprint;
        if (fingerprint != CheckpointFile::parameters_key(common.parameters_text))
          throw InputError("the checkpoint in '" + output.path() +
                           "' was written with other parameters than its "
                           "parameters.prm holds now");
        ar >> current >> done >> case_state;
      }
    catch (const boost::archive::archive_exception &e)
      {
        throw InputError("the checkpoint in '" + output.path() +
                         "' cannot be read: " + e.what());
      }
    const std::size_t n_cases = study.enabled() ? study.cases.size() : 1;
    if (current > n_cases || done.size() != (study.enabled() ? current : 0))
      throw InputError("the checkpoint in '" + output.path() +
                       "' does not fit the scene");
    run_cases(current, std::move(done), case_state);
  }

  void
  SingleParticleScene::write_results(const RunResult &run, const bool final) const
  {
    std::vector<double> phi, P;
    for (const auto &row : run.levels)
      {
        phi.push_back(row.phi);
        P.push_back(row.P_over_E);
      }
    const auto K = bulk_modulus_models::finite_difference(phi, P);
    using Row    = LevelResult;
    RowTable<Row> table;
    // one line per column
    // clang-format off
    table
      .column("level", [](const Row &, std::size_t l) { return l + 1.0; })
      .column("applied_P_over_E", [](const Row &r, auto) { return r.applied_P_over_E; })
      .column("P_over_E", [](const Row &r, auto) { return r.P_over_E; })
      .column("phi", [](const Row &r, auto) { return r.phi; })
      .column("eps_v", [&run](const Row &r, auto) { return -std::log(run.phi_0 / r.phi); })
      .column("K_over_E", [&K](const Row &, std::size_t l) { return K[l]; })
      .column("J_min", [](const Row &r, auto) { return r.run.last.min_J; })
      .column("J_max", [](const Row &r, auto) { return r.run.last.max_J; })
      .column("area_change", [](const Row &r, auto) { return r.area_change; })
      .column("max_penetration_over_d", [](const Row &r, auto) { return r.max_penetration; })
      .column("newton_iterations", [](const Row &r, auto) { return r.run.newton_iterations; })
      .column("nlgs_iterations", [](const Row &r, auto) { return r.run.nlgs_sweeps; })
      .column("nlgs_error", [](const Row &r, auto) { return r.run.last.nlgs_error; })
      .column("steps", [](const Row &r, auto) { return r.run.steps; })
      .column("cuts", [](const Row &r, auto) { return r.run.cuts; })
      .column("seconds", [](const Row &r, auto) { return r.seconds; });
    // clang-format on
    output.write_atomically("statistics.csv", table.to_csv(run.levels));
    CsvTable shapes({"level", "node", "x", "y"});
    for (std::size_t l = 0; l < run.levels.size(); ++l)
      for (std::size_t a = 0; a < run.levels[l].shape.size(); ++a)
        {
          shapes.new_row();
          shapes.set("level", double(l + 1));
          shapes.set("node", double(a));
          shapes.set("x", run.levels[l].shape[a][0]);
          shapes.set("y", run.levels[l].shape[a][1]);
        }
    output.write_atomically("shapes.csv", shapes.to_string());
    write_summary(run, phi, P, final);
  }

  void
  SingleParticleScene::write_summary(const RunResult           &run,
                                     const std::vector<double> &phi,
                                     const std::vector<double> &P,
                                     const bool                 final) const
  {
    const NeoHookeanPlaneStrain law =
        NeoHookeanPlaneStrain::from_parameters(common.material);
    const double kappa_over_mu = law.bulk_modulus() / law.shear_modulus();
    JsonSummary  summary;
    summary.set("phi_p0", run.phi_0);
    summary.set("levels", static_cast<unsigned int>(run.levels.size()));
    summary.set("complete", final);
    summary.set("final_P_over_E", run.levels.back().P_over_E);
    summary.set("final_phi", run.levels.back().phi);
    if (!particle.plates)
      summary.set("contact_edge_angle", run.contact_edge_angle * 180 / M_PI);
    if (common.walls.mode == RigidWall::Mode::pressure && phi.size() >= 3 &&
        !particle.plates)
      {
        const auto fit = fit_single_particle_law(phi, P, run.phi_0);
        // a fit that failed leaves no number rather than a NaN (and the run its
        // summary)
        const bool finite = std::isfinite(fit.b) && std::isfinite(fit.b_error) &&
                            std::isfinite(fit.phi_max) &&
                            std::isfinite(fit.phi_max_error) &&
                            std::isfinite(fit.r_squared);
        if (finite)
          {
            summary.set("b", fit.b);
            summary.set("b_standard_error", fit.b_error);
            summary.set("phi_pmax", fit.phi_max);
            summary.set("phi_pmax_standard_error", fit.phi_max_error);
            summary.set("fit_R2", fit.r_squared);
          }
        summary.set("fit_converged", fit.converged && finite);
        if (log && final)
          {
            if (finite)
              *log << "fit: b = " << fit.b << " +- " << fit.b_error
                   << ", phi_pmax = " << fit.phi_max << " +- " << fit.phi_max_error
                   << ", R^2 = " << fit.r_squared << std::endl;
            else
              *log << "fit: the paper's law does not fit these levels (a non-finite "
                      "b, phi_pmax or error): no b in summary.json"
                   << std::endl;
          }
      }
    double       max_penetration = 0, max_area_change = 0;
    unsigned int cuts = 0;
    for (const auto &row : run.levels)
      {
        max_penetration = std::max(max_penetration, row.max_penetration);
        max_area_change = std::max(max_area_change, std::abs(row.area_change));
        cuts += row.run.cuts;
      }
    if (particle.plates && final)
      {
        // Hertz (plane strain cylinder): a^2 = 4 P R / (pi E*), E* = E / (1 - nu^2);
        // approach delta = 2 P (1 - nu^2) / (pi E) (2 ln(4 R / a) - 1)
        const double E = law.youngs_modulus(), P = run.levels.back().applied_P_over_E * E;
        const double nu = (3 * law.bulk_modulus() - 2 * law.shear_modulus()) /
                          (2 * (3 * law.bulk_modulus() + law.shear_modulus()));
        const double R       = 0.5 * particle.diameter;
        const double a_exact = hertz_half_width(law, P, R);
        const double delta_exact =
            2 * P * (1 - nu * nu) / (M_PI * E) * (2 * std::log(4 * R / a_exact) - 1);
        summary.set("hertz_half_width", run.hertz_half_width);
        summary.set("hertz_half_width_exact", a_exact);
        summary.set("hertz_half_width_error",
                    std::abs(run.hertz_half_width - a_exact) / a_exact);
        summary.set("hertz_a_over_R", run.hertz_half_width / R);
        summary.set("hertz_contact_nodes", static_cast<long>(run.contact_nodes));
        summary.set("hertz_pressure_error", run.hertz_pressure_error);
        summary.set("approach", run.approach);
        CsvTable profile({"x", "pressure", "hertz_pressure"});
        for (const auto &row : run.hertz_profile)
          {
            profile.new_row();
            profile.set("x", row[0]);
            profile.set("pressure", row[1]);
            profile.set("hertz_pressure", row[2]);
          }
        output.write_atomically("hertz_pressure.csv", profile.to_string());
        summary.set("approach_formula", delta_exact);
        summary.set("approach_error", std::abs(run.approach - delta_exact) / delta_exact);
        if (log)
          *log << "Hertz: a = " << run.hertz_half_width << " (exact " << a_exact
               << "), pressure L2 error " << run.hertz_pressure_error
               << ", approach = " << run.approach << " (formula " << delta_exact << "), "
               << run.contact_nodes << " contact nodes" << std::endl;
      }
    summary.set("max_penetration_over_d", max_penetration);
    summary.set("max_area_change", max_area_change);
    summary.set("step_cuts", cuts);
    summary.set("degree", run.degree);
    summary.set("refinement", run.refinement);
    summary.set("dofs", static_cast<long>(run.dofs));
    summary.set("kappa_over_mu", kappa_over_mu);
    summary.set("total_seconds", run.total_seconds);
    output.write_atomically("summary.json", summary.to_string());
  }
} // namespace softgrain
