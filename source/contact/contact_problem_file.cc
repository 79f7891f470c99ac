// A run's contact problem on disk: written by the integrator when asked
// (--write-contact-problems), read back by --solve-contact-problems.
#include <softgrain/base/checksum.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/shortened_text.h>
#include <softgrain/contact/contact_problem_file.h>

#include <climits>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

namespace softgrain
{
  namespace
  {
    /// the first line; raise the version whenever the payload's layout changes
    constexpr const char *format_line = "softgrain contact problem, format 1\n";

    class Writer
    {
    public:
      template <typename T>
      void
      put(const T value)
      {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes.append(reinterpret_cast<const char *>(&value), sizeof(T));
      }
      template <typename T>
      void
      put_array(const T *data, const std::size_t n)
      {
        bytes.append(reinterpret_cast<const char *>(data), n * sizeof(T));
      }
      void
      put_vector(const Eigen::VectorXd &v)
      {
        put<std::uint64_t>(v.size());
        put_array(v.data(), v.size());
      }
      std::string bytes;
    };

    /// reads the payload, every read checked against its end
    class Reader
    {
    public:
      Reader(const std::string &bytes_, const std::string &file_)
          : bytes(bytes_)
          , file(file_)
      {
      }
      [[noreturn]] void
      fail(const std::string &why) const
      {
        throw InputError("contact problem file '" + shortened(file) + "': " + why);
      }
      template <typename T>
      T
      get()
      {
        T value;
        get_array(&value, 1);
        return value;
      }
      template <typename T>
      void
      get_array(T *data, const std::size_t n)
      {
        if (n > (bytes.size() - at) / sizeof(T))
          fail("the payload ends early (damaged or not written by this format)");
        std::memcpy(data, bytes.data() + at, n * sizeof(T));
        at += n * sizeof(T);
      }
      /// a count of items of @p item_size bytes each that the rest can hold
      std::size_t
      count(const std::size_t item_size, const char *what)
      {
        const auto n = get<std::uint64_t>();
        if (n > (bytes.size() - at) / item_size)
          fail(std::string("the size of ") + what + " (" + std::to_string(n) +
               ") is more than the file holds");
        return n;
      }
      Eigen::VectorXd
      get_vector(const char *what)
      {
        Eigen::VectorXd v(count(sizeof(double), what));
        get_array(v.data(), v.size());
        return v;
      }
      bool
      at_end() const
      {
        return at == bytes.size();
      }

    private:
      const std::string &bytes;
      const std::string &file;
      std::size_t        at = 0;
    };
  } // namespace

  std::string
  contact_problem_bytes(const RecordedContactProblem &recorded)
  {
    Writer                           w;
    const ContactSolver::Parameters &s = recorded.solver;
    const ContactSolver::Result     &r = recorded.result;
    w.put<std::uint32_t>(recorded.level);
    w.put<std::uint32_t>(recorded.solve);
    w.put<std::int32_t>(static_cast<std::int32_t>(s.method));
    w.put<std::int32_t>(static_cast<std::int32_t>(s.active_set));
    w.put<double>(s.tolerance);
    w.put<std::uint32_t>(s.lemke_max_contacts);
    w.put<std::uint32_t>(s.newton_max_contacts);
    w.put<double>(s.regularisation);
    w.put<double>(s.nlgs.tolerance);
    w.put<std::uint32_t>(s.nlgs.max_iterations);
    w.put<double>(s.nlgs.relaxation);
    w.put<std::uint32_t>(s.nlgs.check_interval);
    w.put<std::uint32_t>(s.nlgs.progress_window);
    w.put<std::uint8_t>(r.converged);
    w.put<double>(r.error);
    w.put<std::uint32_t>(r.nlgs_sweeps);
    w.put<std::uint32_t>(r.active_set_iterations);
    w.put<std::uint32_t>(r.primal_iterations);
    w.put<std::uint32_t>(r.active_set_factorisations);

    const FrictionContactProblem                &p = recorded.problem;
    Eigen::SparseMatrix<double, Eigen::RowMajor> W = p.W;
    W.makeCompressed();
    w.put<std::uint32_t>(p.n_contacts);
    w.put<std::uint64_t>(W.rows());
    w.put<std::uint64_t>(W.cols());
    w.put<std::uint64_t>(W.nonZeros());
    // Eigen's own 32-bit indices (a level-30 problem of N_p = 1500: 9.5e6 entries)
    static_assert(sizeof(*W.innerIndexPtr()) == sizeof(std::int32_t));
    w.put_array(W.outerIndexPtr(), W.rows() + 1);
    w.put_array(W.innerIndexPtr(), W.nonZeros());
    w.put_array(W.valuePtr(), W.nonZeros());
    w.put<std::uint64_t>(p.rank_one.size());
    for (const auto &term : p.rank_one)
      {
        w.put<double>(term.coefficient);
        w.put<std::uint64_t>(term.contacts.size());
        for (const unsigned int c : term.contacts)
          w.put<std::uint32_t>(c);
      }
    w.put_vector(p.q);
    w.put_vector(p.mu);
    w.put<double>(p.q_scale);
    w.put_vector(recorded.warm_start);
    w.put_vector(recorded.answer);

    std::ostringstream header;
    header << format_line << w.bytes.size() << ' '
           << crc32(w.bytes.data(), w.bytes.size()) << '\n';
    return header.str() + w.bytes;
  }

  RecordedContactProblem
  read_contact_problem(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw InputError("contact problem file '" + shortened(path) +
                       "': cannot be opened");
    const auto fail = [&](const std::string &why) {
      throw InputError("contact problem file '" + shortened(path) + "': " + why);
    };
    const std::size_t format_size = std::strlen(format_line);
    std::string       format(format_size, '\0');
    in.read(format.data(), format_size);
    if (format != format_line)
      {
        if (format.rfind("softgrain contact problem", 0) == 0)
          fail("written in another format version (this softgrain reads \"" +
               std::string(format_line, format_size - 1) + "\")");
        fail("not a softgrain contact problem (it does not start with \"" +
             std::string(format_line, format_size - 1) + "\")");
      }
    std::string sizes_line;
    if (!std::getline(in, sizes_line))
      fail("the header ends early");
    std::istringstream sizes(sizes_line);
    unsigned long long length = 0, sum = 0;
    if (!(sizes >> length >> sum))
      fail("the header's length and checksum cannot be read");
    const std::streamoff start = in.tellg();
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (start < 0 || size < start ||
        static_cast<unsigned long long>(size - start) != length)
      fail("the payload has " + std::to_string(size - start) +
           " bytes where the header says " + std::to_string(length) +
           " (truncated or appended to)");
    std::string payload(length, '\0');
    in.seekg(start);
    in.read(payload.data(), length);
    if (!in)
      fail("cannot be read");
    if (crc32(payload.data(), payload.size()) != sum)
      fail("the checksum does not hold (the file is damaged)");

    Reader                     r(payload, path);
    RecordedContactProblem     recorded;
    ContactSolver::Parameters &s = recorded.solver;
    recorded.level               = r.get<std::uint32_t>();
    recorded.solve               = r.get<std::uint32_t>();
    const auto method            = r.get<std::int32_t>();
    const auto active_set        = r.get<std::int32_t>();
    if (method < 0 || method > static_cast<std::int32_t>(ContactSolver::Method::lemke) ||
        active_set < 0 ||
        active_set > static_cast<std::int32_t>(ContactSolver::ActiveSet::proximal))
      fail("the solver's method is not one this softgrain knows");
    s.method                      = static_cast<ContactSolver::Method>(method);
    s.active_set                  = static_cast<ContactSolver::ActiveSet>(active_set);
    s.tolerance                   = r.get<double>();
    s.lemke_max_contacts          = r.get<std::uint32_t>();
    s.newton_max_contacts         = r.get<std::uint32_t>();
    s.regularisation              = r.get<double>();
    s.nlgs.tolerance              = r.get<double>();
    s.nlgs.max_iterations         = r.get<std::uint32_t>();
    s.nlgs.relaxation             = r.get<double>();
    s.nlgs.check_interval         = r.get<std::uint32_t>();
    s.nlgs.progress_window        = r.get<std::uint32_t>();
    ContactSolver::Result &res    = recorded.result;
    res.converged                 = r.get<std::uint8_t>() != 0;
    res.error                     = r.get<double>();
    res.nlgs_sweeps               = r.get<std::uint32_t>();
    res.active_set_iterations     = r.get<std::uint32_t>();
    res.primal_iterations         = r.get<std::uint32_t>();
    res.active_set_factorisations = r.get<std::uint32_t>();

    FrictionContactProblem &p = recorded.problem;
    p.n_contacts              = r.get<std::uint32_t>();
    const auto rows = r.get<std::uint64_t>(), cols = r.get<std::uint64_t>(),
               nnz = r.get<std::uint64_t>();
    if (rows != 2ull * p.n_contacts || cols != rows)
      fail("W is " + std::to_string(rows) + " x " + std::to_string(cols) + " for " +
           std::to_string(p.n_contacts) + " contacts");
    if (nnz > payload.size() / sizeof(double) || nnz > INT32_MAX)
      fail("W's number of entries is more than the file holds");
    std::vector<std::int32_t> outer(rows + 1), inner(nnz);
    std::vector<double>       values(nnz);
    r.get_array(outer.data(), outer.size());
    r.get_array(inner.data(), inner.size());
    r.get_array(values.data(), values.size());
    if (outer[0] != 0 || outer[rows] != static_cast<std::int64_t>(nnz))
      fail("W's row starts do not span its entries");
    // row by row, each row's columns increasing (as Eigen keeps them)
    for (std::uint64_t i = 0; i < rows; ++i)
      {
        if (outer[i + 1] < outer[i])
          fail("W's row starts decrease at row " + std::to_string(i));
        for (std::int32_t k = outer[i]; k < outer[i + 1]; ++k)
          if (inner[k] < 0 || inner[k] >= static_cast<std::int64_t>(cols) ||
              (k > outer[i] && inner[k] <= inner[k - 1]))
            fail("W's column indices in row " + std::to_string(i) +
                 " are out of range or not increasing");
      }
    p.W = Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>>(
        rows, cols, nnz, outer.data(), inner.data(), values.data());
    const std::size_t n_terms = r.count(sizeof(double) + 8, "the walls' terms");
    p.rank_one.resize(n_terms);
    for (auto &term : p.rank_one)
      {
        term.coefficient = r.get<double>();
        term.contacts.resize(r.count(sizeof(std::uint32_t), "a wall's contacts"));
        for (unsigned int &c : term.contacts)
          {
            c = r.get<std::uint32_t>();
            if (c >= p.n_contacts)
              fail("a wall's term names contact " + std::to_string(c) + " of " +
                   std::to_string(p.n_contacts));
          }
      }
    p.q                  = r.get_vector("q");
    p.mu                 = r.get_vector("mu");
    p.q_scale            = r.get<double>();
    recorded.warm_start  = r.get_vector("the warm start");
    recorded.answer      = r.get_vector("the answer");
    const Eigen::Index n = p.n_contacts;
    if (p.q.size() != 2 * n || p.mu.size() != n || recorded.warm_start.size() != 2 * n ||
        recorded.answer.size() != 2 * n)
      fail("q, mu, the warm start or the answer does not have the size of " +
           std::to_string(n) + " contacts");
    if (!r.at_end())
      fail("there are bytes after the answer");
    return recorded;
  }
} // namespace softgrain
