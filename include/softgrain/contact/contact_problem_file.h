#pragma once

#include <softgrain/contact/contact_solver.h>
#include <softgrain/contact/friction_contact_problem.h>

#include <string>

namespace softgrain
{
  /// One contact solve of a run, as the integrator handed it to ContactSolver: the
  /// problem (W with its walls' rank-one terms, q, mu, q_scale), the warm start, the
  /// solver's settings and what it answered. `softgrain --write-contact-problems`
  /// writes these, `softgrain --solve-contact-problems` solves them again, so that a
  /// study of the contact solver can be re-run on a run's own problems
  /// (doc/contact.md, "A run's contact problems, written and solved again").
  struct RecordedContactProblem
  {
    FrictionContactProblem    problem;
    Eigen::VectorXd           warm_start; ///< r on entry
    Eigen::VectorXd           answer;     ///< r the run's solve returned
    ContactSolver::Parameters solver;
    ContactSolver::Result     result;    ///< the run's solve's result
    unsigned int              level = 0; ///< the scene's level (1-based), 0: none
    unsigned int              solve = 0; ///< the solve's number in the run (1-based)
  };

  /// The bytes of a contact problem file: a text line naming the format, the payload's
  /// length and CRC-32, the payload (binary, this machine's byte order).
  std::string
  contact_problem_bytes(const RecordedContactProblem &recorded);

  /// Reads a file written from contact_problem_bytes(). Throws InputError naming the
  /// file and what is wrong (not such a file, another format version, truncated, a
  /// checksum that does not hold, sizes that do not fit together).
  RecordedContactProblem
  read_contact_problem(const std::string &path);
} // namespace softgrain
