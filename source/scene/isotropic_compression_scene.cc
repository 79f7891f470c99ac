#include <softgrain/analysis/body_overlap.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/interruption.h>
#include <softgrain/body/body_meshes.h>
#include <softgrain/io/checkpoint_file.h>
#include <softgrain/io/csv_table.h>
#include <softgrain/io/json_summary.h>
#include <softgrain/io/level_output.h>
#include <softgrain/io/row_table.h>
#include <softgrain/io/state_archive.h>
#include <softgrain/scene/isotropic_compression_scene.h>

#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>

#include <cmath>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

namespace softgrain
{
  IsotropicCompressionScene::IsotropicCompressionScene(dealii::ParameterHandler &prm,
                                                       std::ostream             *log_)
      : output(OutputParameters::parsed(prm))
      , common(prm)
      , log(log_)
  {
    body_contact.parse(prm);
    body_contact.enabled = true;
    sample_parameters.parse(prm);
    models.parse(prm);
    threads.parse(prm);
    if (common.walls.mode != RigidWall::Mode::pressure)
      throw InputError("Walls/Mode must be pressure for Scene = isotropic_compression");

    const unsigned int k = common.finite_element.degree, r = common.mesh.refinement;
    if (MeshParameters::disk_dofs(k, r, common.mesh.boundary_refinements) *
            sample_parameters.n_particles >
        common.mesh.max_dofs)
      throw InputError("parameter 'Mesh/Global refinement' = " + std::to_string(r) +
                       " with degree " + std::to_string(k) + " and " +
                       std::to_string(sample_parameters.n_particles) +
                       " particles exceeds 'Mesh/Maximum DoFs' (all bodies together)");
    common.mesh.check_disk_carries_contact(k, r, 4);
    packing = make_sample(sample_parameters);
  }

  namespace
  {
    /// The sample's disks as bodies, one triangulation each.
    std::vector<std::unique_ptr<DeformableBody<2>>>
    make_bodies(const Sample                 &packing,
                const ContactSceneParameters &common,
                const NeoHookeanPlaneStrain  &law)
    {
      std::vector<std::unique_ptr<DeformableBody<2>>> bodies;
      for (const auto &disk : packing.disks)
        {
          bodies.push_back(
              std::make_unique<DeformableBody<2>>(common.finite_element, law));
          body_meshes::disk(bodies.back()->triangulation(),
                            disk.centre,
                            0.5 * disk.diameter,
                            common.mesh.refinement);
          body_meshes::refine_boundary_layer(bodies.back()->triangulation(),
                                             common.mesh.boundary_refinements);
          bodies.back()->setup();
        }
      return bodies;
    }

    /// The granular state of the current contact forces (Love-Weber over the box),
    /// stresses over @p E, and the number of node contacts that carry a force.
    std::pair<GranularState, std::size_t>
    granular_state_now(const MoreauJeanIntegrator                            &integrator,
                       const std::vector<std::unique_ptr<DeformableBody<2>>> &bodies,
                       const std::vector<double>                             &radii,
                       const BoxWalls                                        &walls,
                       const double                                           d,
                       const double                                           E,
                       const unsigned int min_contacts)
    {
      std::vector<Point<2>> centroids(bodies.size());
      for (unsigned int b = 0; b < bodies.size(); ++b)
        centroids[b] = bodies[b]->current_centroid(bodies[b]->displacement());
      const std::vector<ContactForce> forces = contact_forces(integrator);
      GranularState                   state  = granular_state(
          forces, centroids, radii, walls.width() * walls.height(), d, min_contacts);
      state.sigma /= E;
      state.pressure /= E;
      state.sigma_l /= E;
      return {state, forces.size()};
    }

    /// The areas enclosed by the bodies' boundary polygons, summed (in one running
    /// sum over bodies and nodes).
    double
    polygon_areas(const MoreauJeanIntegrator &integrator)
    {
      double area = 0;
      for (unsigned int b = 0; b < integrator.n_bodies(); ++b)
        {
          const std::size_t n = integrator.nodes(b).size();
          for (unsigned int a = 0; a < n; ++a)
            {
              const Point<2> p = integrator.node_position(a, b),
                             q = integrator.node_position((a + 1) % n, b);
              area += 0.5 * (p[0] * q[1] - q[0] * p[1]);
            }
        }
      return area;
    }

    /// The bodies' overlap on their curved boundaries, 64 points per face: with 16, a
    /// chord of an 8-face disk sags by 3e-4 R, about the thickness of an overlap of
    /// 1e-4 of the disk's area, and 9e-5 was measured where 1.3e-4 is
    BodyOverlap
    curved_overlap(const MoreauJeanIntegrator &integrator)
    {
      std::vector<std::vector<Point<2>>> outlines;
      for (unsigned int b = 0; b < integrator.n_bodies(); ++b)
        {
          std::vector<Point<2>> x(integrator.nodes(b).size());
          for (unsigned int a = 0; a < x.size(); ++a)
            x[a] = integrator.node_position(a, b);
          outlines.push_back(sampled_outline(integrator.boundary_curve(b), x, 64));
        }
      return body_overlap(outlines);
    }
  } // namespace

  std::vector<IsotropicCompressionScene::LevelResult>
  IsotropicCompressionScene::compress(const bool write_files)
  {
    threads.apply();
    dealii::Timer               timer;
    const NeoHookeanPlaneStrain law =
        NeoHookeanPlaneStrain::from_parameters(common.material);
    const auto                             bodies = make_bodies(packing, common, law);
    std::vector<DeformableBody<2> *>       pointers;
    std::vector<const DeformableBody<2> *> written;
    std::vector<double>                    area_0, radii;
    for (std::size_t b = 0; b < bodies.size(); ++b)
      {
        pointers.push_back(bodies[b].get());
        written.push_back(bodies[b].get());
        area_0.push_back(bodies[b]->reference_volume());
        radii.push_back(0.5 * packing.disks[b].diameter);
      }
    const double         d = packing.mean_diameter, E = law.youngs_modulus();
    BoxWalls             walls(common.walls, 0, packing.side, 0, packing.side);
    MoreauJeanIntegrator integrator(pointers,
                                    walls.walls(),
                                    common.material.density,
                                    common.time_integration,
                                    common.contact_solver,
                                    body_contact,
                                    d,
                                    common.contact_discretisation);
    integrator.record_contact_problems(write_files ? recorder.get() : nullptr);
    if (log)
      {
        std::size_t n_dofs = 0;
        for (const auto &body : bodies)
          n_dofs += body->n_dofs();
        *log << "isotropic compression: " << packing.disks.size() << " disks, Q"
             << common.finite_element.degree << " refinement " << common.mesh.refinement
             << ", " << n_dofs << " DoFs, box " << packing.side << " (phi "
             << sample_parameters.initial_phi << "), mu " << body_contact.friction << ", "
             << dealii::MultithreadInfo::n_threads() << " threads" << std::endl;
      }
    // rattlers: fewer than 3 loaded contacts without friction, 2 with
    const unsigned int min_contacts = body_contact.friction > 0 ? 2 : 3;
    const auto         granular_now = [&]() {
      return granular_state_now(integrator, bodies, radii, walls, d, E, min_contacts);
    };
    TimeStepController time_steps(common.time_steps);
    LevelRunner        runner(
        integrator,
        walls,
        common.equilibrium,
        time_steps,
        E,
        d,
        [&]() {
          return granular_now().first;
        },
        common.output.progress_interval,
        log);
    LevelOutput              files(output);
    std::vector<LevelResult> levels;
    const auto              &P = common.programme.levels;
    // a resumed run: everything as it stood at the checkpoint
    unsigned int first_level    = 0;
    double       seconds_before = 0;
    if (!checkpoint_payload.empty())
      {
        try
          {
            std::istringstream              in(checkpoint_payload);
            boost::archive::binary_iarchive ar(in, state_archive_flags);
            std::string                     fingerprint;
            ar &fingerprint &first_level &levels &seconds_before &files &integrator
                &time_steps &runner;
          }
        catch (const boost::archive::archive_exception &e)
          {
            throw InputError("the checkpoint in '" + output.path() +
                             "' cannot be read: " + e.what());
          }
        if (first_level > P.size() || levels.size() != first_level)
          throw InputError("the checkpoint in '" + output.path() +
                           "' does not fit the pressure programme");
        if (log && first_level == P.size())
          *log << "the run was complete: its summary is written again" << std::endl;
        else if (log)
          *log << "resuming at level " << first_level + 1
               << (runner.in_level() ? " (in the middle of it)" : "") << " after "
               << seconds_before << " s of the run" << std::endl;
      }
    // checkpoints between steps: every 'Checkpoint interval' and when stopped
    CheckpointSchedule schedule(common.output.checkpoint_interval);
    const auto         checkpoint_now = [&](const unsigned int next_level) {
      write_checkpoint(next_level,
                       levels,
                       seconds_before + timer.wall_time(),
                       files,
                       integrator,
                       time_steps,
                       runner);
      schedule.written();
    };
    unsigned int current_level = first_level;
    const auto   between_steps = [&]() {
      if (!write_files || !common.output.checkpoints)
        return;
      if (schedule.due())
        checkpoint_now(current_level);
    };
    for (std::size_t l = first_level; l < P.size(); ++l)
      {
        current_level = l;
        if (recorder)
          recorder->set_level(l + 1);
        dealii::Timer level_timer;
        LevelResult   row;
        row.applied_P_over_E = P[l];
        row.run = runner.run(l, l == 0 ? P[0] : P[l - 1], P[l], between_steps);

        // --- measurements at equilibrium
        row.P_over_E = walls.contact_pressure(integrator.wall_contact_forces()) / E;
        // phi from the geometry the contact keeps apart. Node to segment keeps nodes
        // outside the other bodies' polygons, not the curved element edges between
        // them: phi from the polygons, so sum of polygon areas <= box area; the
        // finite-element areas exceed the polygons by the edge bulges (2.5 % at 16
        // boundary nodes: a regular 16-gon has 0.9745 of its circle's area, the Q2 disk
        // 0.9992) and can give phi > 1 near full compression. Mortar and points to
        // curve act on the curved faces: phi from the bodies' own areas (phi_fe)
        double solid = 0;
        for (unsigned int b = 0; b < bodies.size(); ++b)
          {
            const double A = bodies[b]->current_volume(bodies[b]->displacement());
            solid += A;
            row.max_area_change =
                std::max(row.max_area_change, std::abs(A - area_0[b]) / area_0[b]);
          }
        const double box = walls.width() * walls.height();
        row.phi_fe       = solid / box;
        row.phi          = common.contact_discretisation.on_curve()
                               ? row.phi_fe
                               : polygon_areas(integrator) / box;
        std::tie(row.granular, row.node_contacts) = granular_now();
        row.max_penetration = row.run.max_penetration / packing.d_min;
        row.penetration     = row.run.last.max_penetration / packing.d_min;
        row.max_overlap     = curved_overlap(integrator).max_pair_fraction;
        row.seconds         = level_timer.wall_time();
        levels.push_back(row);

        if (write_files)
          {
            // the results so far: a run that fails or is stopped later keeps them
            write_statistics(levels);
            write_summary(levels, seconds_before + timer.wall_time(), false);
            if (common.output.write_vtu)
              files.write_vtu(l + 1, written);
            if (l == 0 || l + 1 == P.size())
              files.write_snapshot(
                  l == 0 ? "first" : "last", l + 1, row.P_over_E, written, walls.walls());
            if (common.output.checkpoints)
              checkpoint_now(l + 1);
          }
        if (log)
          log_level(l, P.size(), row, seconds_before + timer.wall_time());
      }
    run_seconds = seconds_before + timer.wall_time();
    return levels;
  }

  void
  IsotropicCompressionScene::write_checkpoint(const unsigned int              next,
                                              const std::vector<LevelResult> &levels,
                                              const double                    seconds,
                                              const LevelOutput              &files,
                                              const MoreauJeanIntegrator     &integrator,
                                              const TimeStepController       &time_steps,
                                              const LevelRunner &runner) const
  {
    std::ostringstream out;
    {
      boost::archive::binary_oarchive ar(out, state_archive_flags);
      const std::string               fingerprint =
          CheckpointFile::parameters_key(common.parameters_text);
      ar << fingerprint << next << levels << seconds << files << integrator << time_steps
         << runner;
    }
    CheckpointFile::write(output, out.str());
  }

  void
  IsotropicCompressionScene::log_level(const std::size_t  l,
                                       const std::size_t  n_levels,
                                       const LevelResult &row,
                                       const double       elapsed) const
  {
    *log << "  level " << std::setw(3) << l + 1 << "/" << n_levels << "  P/E "
         << std::setw(10) << std::setprecision(4) << row.P_over_E << " (granular "
         << std::setprecision(4) << row.granular.pressure << ")  phi " << std::setw(8)
         << std::setprecision(6) << row.phi << "  Z " << std::setprecision(3)
         << row.granular.Z << "  steps " << row.run.steps << "  newton "
         << row.run.newton_iterations << "  nlgs " << row.run.nlgs_sweeps << "  elapsed "
         << std::setprecision(3) << elapsed << " s  remaining ~" << std::setprecision(3)
         << elapsed / (l + 1) * (n_levels - l - 1) << " s" << std::endl;
  }

  namespace
  {
    using Row = IsotropicCompressionScene::LevelResult;

    // one line per column
    // clang-format off
    /// The columns of a level's cost: iterations, solver work, steps, times.
    void
    add_work_columns(RowTable<Row> &table)
    {
      table
        .column("newton_iterations", [](const Row &r, auto) { return r.run.newton_iterations; })
        .column("nlgs_iterations", [](const Row &r, auto) { return r.run.nlgs_sweeps; })
        .column("nlgs_error", [](const Row &r, auto) { return r.run.max_nlgs_error; })
        .column("contact_solves", [](const Row &r, auto) { return r.run.work.contact_solves; })
        .column("active_set_iterations", [](const Row &r, auto) { return r.run.work.active_set_iterations; })
        .column("primal_iterations", [](const Row &r, auto) { return r.run.work.primal_iterations; })
        .column("active_set_factorisations", [](const Row &r, auto) { return r.run.work.active_set_factorisations; })
        .column("body_factorisations", [](const Row &r, auto) { return r.run.work.body_factorisations; })
        .column("granular_rejections", [](const Row &r, auto) { return r.run.granular_rejections; })
        .column("steps", [](const Row &r, auto) { return r.run.steps; })
        .column("cuts", [](const Row &r, auto) { return r.run.cuts; })
        .column("mass_shifts", [](const Row &r, auto) { return r.run.mass_shifts; })
        .column("seconds", [](const Row &r, auto) { return r.seconds; })
        .column("assembly_seconds", [](const Row &r, auto) { return r.run.work.assembly_seconds; })
        .column("factorisation_seconds", [](const Row &r, auto) { return r.run.work.factorisation_seconds; })
        .column("condensation_seconds", [](const Row &r, auto) { return r.run.work.condensation_seconds; })
        .column("detection_seconds", [](const Row &r, auto) { return r.run.work.detection_seconds; })
        .column("contact_seconds", [](const Row &r, auto) { return r.run.work.contact_seconds; });
    }
    // clang-format on
  } // namespace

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
    const auto    K     = bulk_modulus_models::finite_difference(phi, P);
    const double  phi_1 = levels[0].phi;
    RowTable<Row> table;
    // one line per column
    // clang-format off
    table
      .column("level", [](const Row &, std::size_t l) { return l + 1.0; })
      .column("applied_P_over_E", [](const Row &r, auto) { return r.applied_P_over_E; })
      .column("P_over_E", [](const Row &r, auto) { return r.P_over_E; })
      .column("P_over_E_granular", [](const Row &r, auto) { return r.granular.pressure; })
      .column("sigma_xx", [](const Row &r, auto) { return r.granular.sigma[0][0]; })
      .column("sigma_yy", [](const Row &r, auto) { return r.granular.sigma[1][1]; })
      .column("sigma_xy", [](const Row &r, auto) { return 0.5 * (r.granular.sigma[0][1] + r.granular.sigma[1][0]); })
      .column("phi", [](const Row &r, auto) { return r.phi; })
      .column("phi_fe", [](const Row &r, auto) { return r.phi_fe; })
      .column("eps_v", [phi_1](const Row &r, auto) { return -std::log(phi_1 / r.phi); })
      .column("K_over_E", [&K](const Row &, std::size_t l) { return K[l]; })
      .column("Z", [](const Row &r, auto) { return r.granular.Z; })
      .column("contacts", [](const Row &r, auto) { return r.granular.pairs; })
      .column("node_contacts", [](const Row &r, auto) { return r.node_contacts; })
      .column("rattlers", [](const Row &r, auto) { return r.granular.rattlers; })
      .column("sigma_l", [](const Row &r, auto) { return r.granular.sigma_l; })
      .column("eps_l", [](const Row &r, auto) { return r.granular.eps_l; })
      .column("max_penetration", [](const Row &r, auto) { return r.max_penetration; })
      .column("max_overlap_over_area", [](const Row &r, auto) { return r.max_overlap; })
      .column("penetration", [](const Row &r, auto) { return r.penetration; })
      .column("area_change", [](const Row &r, auto) { return r.max_area_change; });
    // clang-format on
    add_work_columns(table);
    output.write_atomically("statistics.csv", table.to_csv(levels));
  }

  void
  IsotropicCompressionScene::run()
  {
    output.create();
    output.write_atomically("parameters.prm", common.parameters_text);
    {
      CsvTable table({"body", "x", "y", "diameter"});
      for (std::size_t b = 0; b < packing.disks.size(); ++b)
        {
          table.new_row();
          table.set("body", double(b));
          table.set("x", packing.disks[b].centre[0]);
          table.set("y", packing.disks[b].centre[1]);
          table.set("diameter", packing.disks[b].diameter);
        }
      output.write_atomically("sample.csv", table.to_string());
    }
    run_levels();
  }

  void
  IsotropicCompressionScene::record_contact_problems(
      const ContactProblemRecorder::Settings &settings)
  {
    const std::size_t n_levels = common.programme.levels.size();
    if (settings.from_level > n_levels)
      throw InputError("--from-level " + std::to_string(settings.from_level) +
                       ": the pressure programme has " + std::to_string(n_levels) +
                       " levels");
    recording = settings;
  }

  void
  IsotropicCompressionScene::run_levels()
  {
    if (recording.every > 0)
      recorder = std::make_unique<ContactProblemRecorder>(output, recording);
    try
      {
        const auto levels = compress(true);
        write_summary(levels, run_seconds, true);
        if (recorder && log)
          *log << recorder->written() << " contact problems written to " << output.path()
               << "/" << ContactProblemRecorder::folder_name << std::endl;
      }
    catch (Interrupted &stop)
      {
        if (common.output.checkpoints)
          stop.resume_folder = output.path();
        throw;
      }
  }

  void
  IsotropicCompressionScene::resume()
  {
    output.reopen();
    const auto loaded = CheckpointFile::read_newest(output.path());
    {
      // before any body is built: a checkpoint of other parameters is refused at once
      std::istringstream              in(loaded.payload);
      boost::archive::binary_iarchive ar(in, state_archive_flags);
      std::string                     fingerprint;
      ar                             &fingerprint;
      if (fingerprint != CheckpointFile::parameters_key(common.parameters_text))
        throw InputError("the checkpoint in '" + output.path() +
                         "' was written with other parameters than its "
                         "parameters.prm holds now");
    }
    checkpoint_payload = loaded.payload;
    if (log)
      {
        for (const auto &why : loaded.rejected)
          *log << "not used: " << why << std::endl;
        *log << "resuming from " << loaded.file << std::endl;
      }
    run_levels();
  }

  void
  IsotropicCompressionScene::write_summary(const std::vector<LevelResult> &levels,
                                           const double                    seconds,
                                           const bool                      complete) const
  {
    std::vector<double> phi, P, Z;
    double max_mismatch = 0, max_penetration = 0, max_area_change = 0, max_overlap = 0;
    for (const auto &row : levels)
      {
        phi.push_back(row.phi);
        P.push_back(row.P_over_E);
        Z.push_back(row.granular.Z);
        max_mismatch = std::max(
            max_mismatch, std::abs(row.granular.pressure - row.P_over_E) / row.P_over_E);
        max_penetration = std::max(max_penetration, row.max_penetration);
        max_overlap     = std::max(max_overlap, row.max_overlap);
        max_area_change = std::max(max_area_change, row.max_area_change);
      }
    const auto  a = bulk_modulus_models::assess(phi, P, Z, models);
    JsonSummary summary;
    // a fit that failed leaves no number rather than a NaN
    auto set_finite = [&summary](const std::string &key, const double value) {
      if (std::isfinite(value))
        summary.set(key, value);
    };
    summary.set("complete", complete);
    summary.set("n_particles", sample_parameters.n_particles);
    summary.set("friction", body_contact.friction);
    summary.set("levels", static_cast<unsigned int>(levels.size()));
    summary.set("Z0", a.Z_0);
    summary.set("phi0", a.phi_0);
    summary.set("final_P_over_E", P.back());
    summary.set("final_phi", phi.back());
    set_finite("coordination_k", a.coordination.k);
    set_finite("coordination_k_standard_error", a.coordination.k_error);
    set_finite("coordination_alpha", a.coordination.alpha);
    set_finite("coordination_alpha_standard_error", a.coordination.alpha_error);
    set_finite("coordination_fit_R2", a.coordination.r_squared);
    summary.set("b_used", models.b);
    summary.set("model_k", models.k);
    summary.set("model_alpha", models.alpha);
    set_finite("phi_max", a.maximum.phi_max);
    set_finite("phi_max_standard_error", a.maximum.phi_max_error);
    summary.set("fit_above_phi", models.fit_from);
    summary.set("coordination_fit_converged", a.coordination.converged);
    summary.set("phi_max_fit_converged", a.maximum.converged);
    summary.set("points_above_phi", a.points_above);
    set_finite("R2_k1", a.R2_k1);
    set_finite("R2_k2", a.R2_k2);
    summary.set("max_pressure_mismatch", max_mismatch);
    summary.set("max_penetration_over_d_min", max_penetration);
    summary.set("max_overlap_over_area", max_overlap);
    summary.set("max_area_change", max_area_change);
    summary.set("run_seconds", seconds);
    output.write_atomically("summary.json", summary.to_string());
    if (log && complete)
      *log << "Z0 = " << a.Z_0 << ", phi0 = " << a.phi_0
           << ", Z - Z0 = " << a.coordination.k << " (phi - phi0)^"
           << a.coordination.alpha << ", phi_max (k2) = " << a.maximum.phi_max
           << ", R^2 above phi = " << models.fit_from << ": Eq. (k1) " << a.R2_k1
           << ", Eq. (k2) " << a.R2_k2 << ", " << seconds << " s" << std::endl;
  }
} // namespace softgrain
