#include <softgrain/base/exceptions.h>
#include <softgrain/io/csv_table.h>
#include <softgrain/io/json_summary.h>
#include <softgrain/scene/verification_errors.h>
#include <softgrain/scene/verification_scene.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/timer.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace softgrain
{
  VerificationScene::VerificationScene(ParameterHandler &prm, std::ostream *log_stream)
      : scene_name(prm.get("Scene"))
      , output(OutputParameters::parsed(prm))
      , law(1, 1)
      , log(log_stream)
  {
    output_parameters.parse(prm);
    threads.parse(prm);

    NeoHookeanPlaneStrain::Parameters material_parameters;
    material_parameters.parse(prm);
    law = NeoHookeanPlaneStrain::from_parameters(material_parameters);
    fe_parameters.parse(prm);
    solver_parameters.parse(prm);

    mesh.parse(prm);
    if (mesh.boundary_refinements > 0)
      throw InputError("parameter 'Mesh/Boundary refinements' is for the contact scenes; "
                       "the verification scenes refine globally (set it to 0)");
    study.parse(prm);
    cases = study.cases;

    problem = verification_problems::create(scene_name, prm, law);

    if (cases.empty())
      check_size(fe_parameters.degree, mesh.refinement);
    for (const auto &[k, r] : cases)
      check_size(k, r);
  }

  VerificationScene::~VerificationScene() = default;

  void
  VerificationScene::check_size(const unsigned int degree, const unsigned int level) const
  {
    Triangulation<2> coarse;
    problem->make_mesh(coarse, 0);
    const double cells = coarse.n_active_cells() * std::pow(4.0, level);
    const double dofs  = 2.0 * std::pow(degree * std::sqrt(cells) + 1.0, 2.0);
    if (dofs > mesh.max_dofs)
      {
        std::ostringstream s;
        s << "parameter 'Mesh/Global refinement' (or 'Refinement study/Refinements') = "
          << level << " with degree " << degree << " gives about " << dofs
          << " DoFs, above 'Mesh/Maximum DoFs' = " << mesh.max_dofs;
        throw InputError(s.str());
      }
  }

  VerificationScene::CaseResult
  VerificationScene::run_case(const unsigned int degree,
                              const unsigned int level,
                              const bool         write_output)
  {
    Timer      timer;
    CaseResult result;
    result.degree     = degree;
    result.refinement = level;

    FiniteElementParameters fe = fe_parameters;
    fe.degree                  = degree;
    DeformableBody<2> body(fe, law);
    problem->make_mesh(body.triangulation(), level);
    body.setup();
    result.cells = body.triangulation().n_active_cells();
    result.dofs  = body.n_dofs();

    CsvTable                                    statistics({"step",
                                                            "load_factor",
                                                            "newton_iterations",
                                                            "line_search_halvings",
                                                            "normalised_residual",
                                                            "J_min",
                                                            "J_max",
                                                            "cuts",
                                                            problem->quantity_name()});
    std::vector<std::pair<double, std::string>> vtu_files;
    double                                      output_seconds = 0;

    StaticSolver<2> solver(solver_parameters, log);
    const auto      dirichlet = problem->dirichlet_conditions();
    const auto      load      = problem->dead_load();
    const auto      on_step   = [&](const StaticSolver<2>::StepReport &report) {
      if (!write_output)
        return;
      Timer output_timer;
      statistics.new_row();
      statistics.set("step", report.step);
      statistics.set("load_factor", report.load_factor);
      statistics.set("newton_iterations", report.newton_iterations);
      statistics.set("line_search_halvings", report.line_search_halvings);
      statistics.set("normalised_residual", report.residual);
      statistics.set("J_min", report.min_J);
      statistics.set("J_max", report.max_J);
      statistics.set("cuts", report.cuts_so_far);
      statistics.set(problem->quantity_name(), problem->quantity(body));
      output.write_atomically("statistics.csv", statistics.to_string());
      if (output_parameters.write_vtu)
        {
          std::ostringstream name;
          name << "solution-" << std::setw(4) << std::setfill('0') << report.step
               << ".vtu";
          body.write_vtu(output.file(name.str()), body.displacement());
          vtu_files.emplace_back(report.load_factor, name.str());
          std::ostringstream pvd;
          DataOutBase::write_pvd_record(pvd, vtu_files);
          output.write_atomically("solution.pvd", pvd.str());
        }
      output_seconds += output_timer.wall_time();
    };
    const auto solve_result = solver.solve(body, dirichlet, load, on_step);

    result.quantity  = problem->quantity(body);
    result.reference = problem->reference_quantity();
    if (std::isfinite(result.reference))
      result.error_quantity =
          result.reference != 0.0
              ? std::abs(result.quantity - result.reference) / std::abs(result.reference)
              : std::abs(result.quantity - result.reference);
    if (const Function<2> *exact = problem->exact_displacement())
      {
        const DisplacementErrors errors = displacement_errors(body, *exact);
        result.has_exact                = true;
        result.error_L2                 = errors.relative_L2;
        result.error_H1                 = errors.relative_H1;
      }
    result.newton_iterations = solve_result.newton_iterations;
    result.steps             = solve_result.steps.size();
    result.cuts              = solve_result.cut_messages.size();
    result.min_J             = solve_result.steps.back().min_J;
    result.max_J             = solve_result.steps.back().max_J;
    result.assembly_seconds  = solve_result.assembly_seconds;
    result.solve_seconds     = solve_result.solve_seconds;
    result.total_seconds     = timer.wall_time() - output_seconds;

    if (write_output)
      {
        JsonSummary summary;
        summary.set("scene", scene_name);
        summary.set("formulation",
                    fe.formulation == Formulation::three_field ? "three-field"
                                                               : "displacement");
        summary.set("degree", degree);
        summary.set("refinement", level);
        summary.set("cells", result.cells);
        summary.set("dofs", static_cast<long>(result.dofs));
        summary.set("shear_modulus", law.shear_modulus());
        summary.set("bulk_modulus", law.bulk_modulus());
        summary.set("kappa_over_mu", law.bulk_modulus() / law.shear_modulus());
        problem->add_to_summary(body, result.quantity, summary);
        if (std::isfinite(result.reference))
          {
            summary.set("reference_value", result.reference);
            summary.set("error_quantity", result.error_quantity);
          }
        if (result.has_exact)
          {
            summary.set("error_L2", result.error_L2);
            summary.set("error_H1", result.error_H1);
          }
        summary.set("load_steps", result.steps);
        summary.set("step_cuts", result.cuts);
        summary.set("newton_iterations", result.newton_iterations);
        summary.set("J_min", result.min_J);
        summary.set("J_max", result.max_J);
        summary.set("assembly_seconds", result.assembly_seconds);
        summary.set("solve_seconds", result.solve_seconds);
        summary.set("total_seconds", result.total_seconds);
        output.write_atomically("summary.json", summary.to_string());
      }
    return result;
  }

  void
  VerificationScene::run()
  {
    threads.apply();
    output.create();
    if (cases.empty())
      {
        if (log)
          *log << scene_name << ": degree " << fe_parameters.degree << ", refinement "
               << mesh.refinement << std::endl;
        const CaseResult r = run_case(fe_parameters.degree, mesh.refinement, true);
        if (log)
          *log << problem->quantity_name() << " = " << std::setprecision(10) << r.quantity
               << "  (reference " << r.reference << ", error " << r.error_quantity
               << "), " << r.dofs << " DoFs, " << r.total_seconds << " s" << std::endl;
        return;
      }

    CsvTable                table = RefinementStudy::convergence_table();
    JsonSummary             summary;
    std::vector<CaseResult> results;
    summary.set("scene", scene_name);
    for (std::size_t c = 0; c < cases.size(); ++c)
      {
        const auto [k, r]       = cases[c];
        std::ostream *saved     = log;
        log                     = nullptr; // one line per case, not per load step
        const CaseResult result = run_case(k, r, false);
        log                     = saved;
        results.push_back(result);
        table.new_row();
        table.set("degree", k);
        table.set("refinement", r);
        table.set("cells", result.cells);
        table.set("dofs", static_cast<double>(result.dofs));
        if (result.has_exact)
          {
            table.set("error_L2", result.error_L2);
            table.set("error_H1", result.error_H1);
          }
        if (std::isfinite(result.reference))
          table.set("error_quantity", result.error_quantity);
        table.set("newton_iterations", result.newton_iterations);
        table.set("assembly_seconds", result.assembly_seconds);
        table.set("solve_seconds", result.solve_seconds);
        table.set("total_seconds", result.total_seconds);
        output.write_atomically("convergence.csv", table.to_string());
        if (log)
          *log << "[" << c + 1 << "/" << cases.size() << "] k=" << k << " ref=" << r
               << " dofs=" << result.dofs << " " << problem->quantity_name() << "="
               << std::setprecision(8) << result.quantity
               << " err_q=" << std::setprecision(3) << result.error_quantity
               << (result.has_exact ? " err_L2=" + std::to_string(result.error_L2) +
                                          " err_H1=" + std::to_string(result.error_H1)
                                    : std::string())
               << " newton=" << result.newton_iterations << " t=" << result.total_seconds
               << "s" << std::endl;
      }
    // observed rates between the two finest levels of each degree
    for (std::size_t c = 1; c < results.size(); ++c)
      if (results[c].degree == results[c - 1].degree && results[c].has_exact)
        {
          const double h_ratio = std::pow(
              2.0, double(results[c].refinement) - double(results[c - 1].refinement));
          const std::string k = std::to_string(results[c].degree);
          summary.set("rate_L2_degree_" + k,
                      std::log(results[c - 1].error_L2 / results[c].error_L2) /
                          std::log(h_ratio));
          summary.set("rate_H1_degree_" + k,
                      std::log(results[c - 1].error_H1 / results[c].error_H1) /
                          std::log(h_ratio));
        }
    summary.set("cases", static_cast<long>(results.size()));
    output.write_atomically("summary.json", summary.to_string());
  }
} // namespace softgrain
