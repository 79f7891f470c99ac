#include <softgrain/base/exceptions.h>
#include <softgrain/contact/friction_contact_problem.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace softgrain
{
  Eigen::VectorXd
  FrictionContactProblem::velocity(const Eigen::VectorXd &r) const
  {
    Eigen::VectorXd u = W * r + q;
    for (const RankOneTerm &term : rank_one)
      {
        double sum = 0;
        for (const unsigned int i : term.contacts)
          sum += r(2 * i);
        for (const unsigned int i : term.contacts)
          u(2 * i) += term.coefficient * sum;
      }
    return u;
  }

  Eigen::MatrixXd
  FrictionContactProblem::dense_delassus() const
  {
    Eigen::MatrixXd dense = Eigen::MatrixXd(W);
    for (const RankOneTerm &term : rank_one)
      for (const unsigned int i : term.contacts)
        for (const unsigned int j : term.contacts)
          dense(2 * i, 2 * j) += term.coefficient;
    return dense;
  }

  Eigen::VectorXd
  FrictionContactProblem::delassus_diagonal() const
  {
    Eigen::VectorXd diagonal = W.diagonal();
    for (const RankOneTerm &term : rank_one)
      for (const unsigned int i : term.contacts)
        diagonal(2 * i) += term.coefficient;
    return diagonal;
  }

  namespace
  {
    /// Whitespace-separated tokens of a text file, with line numbers for messages.
    class TokenReader
    {
    public:
      TokenReader(std::istream &in, const std::string &path)
          : input(in)
          , file(path)
      {
      }

      std::string
      line()
      {
        std::string text;
        while (std::getline(input, text))
          {
            ++line_number;
            if (text.find_first_not_of(" \t\r") != std::string::npos)
              return text;
          }
        fail("unexpected end of file");
        return {};
      }

      double
      number()
      {
        std::string token;
        while (!(current >> token))
          {
            current.clear();
            current.str(line());
          }
        try
          {
            std::size_t  used  = 0;
            const double value = std::stod(token, &used);
            if (used != token.size() || !std::isfinite(value))
              throw std::invalid_argument(token);
            return value;
          }
        catch (const std::exception &)
          {
            fail("'" + token + "' is not a finite number");
          }
        return 0;
      }

      long
      integer(const std::string &what)
      {
        const double value = number();
        if (value != std::floor(value) || value < 0 || value > 1e8)
          fail(what + " must be a non-negative integer");
        return static_cast<long>(value);
      }

      [[noreturn]] void
      fail(const std::string &message) const
      {
        throw InputError("fc2d file '" + file + "', line " + std::to_string(line_number) +
                         ": " + message);
      }

      /// Fails on anything but whitespace after the last number read.
      void
      expect_end()
      {
        std::string token;
        if (current >> token)
          fail("unexpected '" + token.substr(0, 40) + "' after the last number");
        std::string text;
        while (std::getline(input, text))
          {
            ++line_number;
            std::istringstream rest(text);
            if (rest >> token)
              fail("unexpected '" + token.substr(0, 40) + "' after the last number");
          }
      }

      /// Drops the rest of the current line (for header lines read as numbers).
      void
      next_line()
      {
        current.clear();
        current.str("");
      }

      std::istringstream current;
      std::istream      &input;
      std::string        file;
      unsigned int       line_number = 0;
    };
  } // namespace

  FrictionContactProblem
  read_fc2d(const std::string &path)
  {
    std::error_code unreadable;
    if (std::filesystem::is_directory(path, unreadable))
      throw InputError("fc2d file '" + path + "' is a directory");
    std::ifstream in(path);
    if (!in)
      throw InputError("cannot read fc2d file '" + path + "'");
    TokenReader reader(in, path);

    FrictionContactProblem problem;
    if (reader.integer("the dimension") != 2)
      reader.fail("the dimension (line 1) must be 2");
    problem.n_contacts = reader.integer("the number of contacts");
    if (problem.n_contacts == 0)
      reader.fail("the number of contacts must be positive");
    const long storage = reader.integer("the storage kind");
    const long n       = 2 * problem.n_contacts;
    if (reader.integer("the matrix size") != n || reader.integer("the matrix size") != n)
      reader.fail("W must be " + std::to_string(n) + " x " + std::to_string(n));
    // the sizes the header declares against what the file can hold (every number
    // takes at least a digit and a separator), before anything is allocated: a short
    // file that declares 5e7 contacts is an error, not 2 GB of zeros
    if (storage == 0 || storage == 2)
      {
        const double numbers =
            (storage == 0 ? double(n) * n : 0.0) + n + problem.n_contacts;
        std::error_code error;
        const double    bytes = double(std::filesystem::file_size(path, error));
        if (!error && bytes < 2 * numbers)
          reader.fail("the header declares " + std::to_string(problem.n_contacts) +
                      " contacts, " + std::to_string(static_cast<long long>(numbers)) +
                      " numbers at least, but the file has only " +
                      std::to_string(static_cast<long long>(bytes)) + " bytes");
      }

    std::vector<Eigen::Triplet<double>> entries;
    if (storage == 0)
      {
        if (reader.integer("rows") != n || reader.integer("cols") != n)
          reader.fail("the dense W header must say " + std::to_string(n) + " " +
                      std::to_string(n));
        for (long i = 0; i < n; ++i)
          for (long j = 0; j < n; ++j)
            {
              const double value = reader.number();
              if (value != 0.0)
                entries.emplace_back(i, j, value);
            }
      }
    else if (storage == 2)
      {
        // CSparse print: a kind line, two header lines, then per column
        // "col j : locations a to b" followed by "i : value" lines
        reader.next_line();
        reader.integer("the sparse kind");
        reader.next_line();
        const std::string version = reader.line();
        const std::string sizes   = reader.line();
        if (version.find("CSparse") == std::string::npos)
          reader.fail("expected the CSparse header after the sparse kind");
        long           column = -1;
        std::string    text;
        std::streampos position = in.tellg();
        while (std::getline(in, text))
          {
            ++reader.line_number;
            std::istringstream s(text);
            std::string        first;
            if (!(s >> first))
              continue;
            if (first == "col")
              {
                if (!(s >> column) || column < 0 || column >= n)
                  reader.fail("bad column line '" + text + "'");
                position = in.tellg();
                continue;
              }
            std::string colon;
            double      value = 0;
            long        row   = -1;
            try
              {
                std::size_t used = 0;
                row              = std::stol(first, &used);
                if (used != first.size())
                  row = -1;
              }
            catch (const std::exception &)
              {
                row = -1;
              }
            if (row >= 0 && (s >> colon) && colon == ":" && (s >> value))
              {
                if (column < 0 || row >= n)
                  reader.fail("entry outside W: '" + text + "'");
                entries.emplace_back(row, column, value);
                position = in.tellg();
                continue;
              }
            // the first line of q: rewind to it
            in.clear();
            in.seekg(position);
            --reader.line_number;
            break;
          }
        (void)sizes;
      }
    else
      reader.fail("unknown storage kind " + std::to_string(storage) +
                  " (0 = dense, 2 = sparse)");
    reader.next_line();

    problem.W.resize(n, n);
    problem.W.setFromTriplets(entries.begin(), entries.end());
    problem.W.makeCompressed();
    problem.q.resize(n);
    for (long i = 0; i < n; ++i)
      problem.q(i) = reader.number();
    problem.mu.resize(problem.n_contacts);
    for (unsigned int i = 0; i < problem.n_contacts; ++i)
      {
        problem.mu(i) = reader.number();
        if (problem.mu(i) < 0)
          reader.fail("friction coefficient " + std::to_string(i) + " is negative");
      }
    reader.expect_end();
    return problem;
  }

  Eigen::Vector2d
  project_on_coulomb_cone(const Eigen::Vector2d &r, const double mu)
  {
    const double n = r(0), t = r(1);
    // n >= 0 first: with mu = 0 and t = 0 the test |t| <= mu n also holds for n < 0
    if (n >= 0 && std::abs(t) <= mu * n)
      return r;
    if (mu * std::abs(t) <= -n || (mu == 0.0 && n <= 0.0))
      return Eigen::Vector2d::Zero();
    if (mu == 0.0)
      return Eigen::Vector2d(n, 0.0);
    // onto the edge (1, +-mu) / sqrt(1 + mu^2)
    const double s = t > 0 ? 1.0 : -1.0;
    const double a = (n + mu * std::abs(t)) / (1.0 + mu * mu);
    return Eigen::Vector2d(a, s * mu * a);
  }

  double
  natural_map_error(const FrictionContactProblem &problem,
                    const Eigen::VectorXd        &r,
                    const Eigen::VectorXd        &u)
  {
    double sum = 0;
    for (unsigned int i = 0; i < problem.n_contacts; ++i)
      {
        const Eigen::Vector2d ri = r.segment<2>(2 * i);
        Eigen::Vector2d       ui = u.segment<2>(2 * i);
        ui(0) += problem.mu(i) * std::abs(ui(1));
        sum += (ri - project_on_coulomb_cone(ri - ui, problem.mu(i))).squaredNorm();
      }
    const double q_norm = problem.q_scale >= 0 ? problem.q_scale : problem.q.norm();
    const double scale  = std::max({r.norm(), u.norm(), q_norm});
    return std::sqrt(sum) / (scale > 0 ? scale : 1.0);
  }
} // namespace softgrain
