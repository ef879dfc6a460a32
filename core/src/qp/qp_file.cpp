#include "mrqp/qp/qp_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mrqp/error.hpp"

namespace mrqp {
namespace {

using nlohmann::json;

json number(double x) {
  if (std::isnan(x)) throw DataError("QP file: refusing to write NaN");
  if (std::isinf(x)) return x > 0 ? json("inf") : json("-inf");
  return json(x);
}

json vector(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(number(v[i]));
  return a;
}

json matrix(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(vector(m.row(i).transpose()));
  return rows;
}

struct Reader {
  const std::string& file;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw DataError(fmt::format("{}: field '{}': {}", file, field, what));
  }
  const json& at(const json& j, const std::string& key) const {
    if (!j.contains(key)) fail(key, "missing");
    return j.at(key);
  }
  double num(const json& j, const std::string& field) const {
    if (j.is_number()) return j.get<double>();
    if (j.is_string()) {
      const std::string s = j.get<std::string>();
      if (s == "inf") return kInf;
      if (s == "-inf") return -kInf;
    }
    fail(field, fmt::format("expected a number or \"inf\"/\"-inf\", got {}", j.dump()));
  }
  Eigen::VectorXd vec(const json& j, const std::string& key, Eigen::Index size) const {
    const json& a = at(j, key);
    if (!a.is_array() || static_cast<Eigen::Index>(a.size()) != size)
      fail(key, fmt::format("expected an array of {} numbers", size));
    Eigen::VectorXd v(size);
    for (Eigen::Index i = 0; i < size; ++i)
      v[i] = num(a[static_cast<std::size_t>(i)], fmt::format("{}[{}]", key, i));
    return v;
  }
  Eigen::MatrixXd mat(const json& j, const std::string& key, Eigen::Index rows,
                      Eigen::Index cols) const {
    const json& a = at(j, key);
    if (!a.is_array() || static_cast<Eigen::Index>(a.size()) != rows)
      fail(key, fmt::format("expected {} rows", rows));
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i) {
      const json& r = a[static_cast<std::size_t>(i)];
      if (!r.is_array() || static_cast<Eigen::Index>(r.size()) != cols)
        fail(fmt::format("{}[{}]", key, i), fmt::format("expected a row of {} numbers", cols));
      for (Eigen::Index c = 0; c < cols; ++c)
        m(i, c) = num(r[static_cast<std::size_t>(c)], fmt::format("{}[{}][{}]", key, i, c));
    }
    return m;
  }
  std::vector<std::string> names(const json& j, const std::string& key, std::size_t size) const {
    std::vector<std::string> out;
    if (!j.contains(key)) return std::vector<std::string>(size);
    const json& a = j.at(key);
    if (!a.is_array() || a.size() != size) fail(key, fmt::format("expected {} strings", size));
    for (const json& s : a) out.push_back(s.is_string() ? s.get<std::string>() : s.dump());
    return out;
  }
};

QpStatus statusFromString(const Reader& r, const std::string& s) {
  for (QpStatus st :
       {QpStatus::Optimal, QpStatus::Infeasible, QpStatus::MaxIterations, QpStatus::NotConvex,
        QpStatus::NumericalFailure, QpStatus::InvalidInput, QpStatus::Inaccurate})
    if (s == toString(st)) return st;
  r.fail("solution.status", fmt::format("unknown status '{}'", s));
}

}  // namespace

void writeQpFile(const std::filesystem::path& path, const QpFile& f) {
  const QpProblem& p = f.problem;
  json j;
  j["format"] = "mrqp-qp";
  j["version"] = 1;
  j["comment"] = f.comment;
  j["n"] = p.numVariables();
  j["me"] = p.numEqualities();
  j["mi"] = p.numInequalities();
  j["variables"] = f.description.variables;
  j["H"] = matrix(p.H);
  j["g"] = vector(p.g);
  j["A"] = matrix(p.A);
  j["b"] = vector(p.b);
  j["equalities"] = f.description.equalities;
  j["C"] = matrix(p.C);
  j["l"] = vector(p.l);
  j["u"] = vector(p.u);
  j["inequalities"] = f.description.inequalities;
  j["xl"] = vector(p.xl);
  j["xu"] = vector(p.xu);
  j["lower_bound_sources"] = f.description.lowerBounds;
  j["upper_bound_sources"] = f.description.upperBounds;
  if (f.solution) {
    const QpSolution& s = *f.solution;
    j["solution"] = {{"status", toString(s.status)}, {"objective", number(s.objective)},
                     {"iterations", s.iterations},   {"x", vector(s.x)},
                     {"y_eq", vector(s.yEq)},        {"y_ineq", vector(s.yIneq)},
                     {"y_bound", vector(s.yBound)}};
  }
  std::ofstream out(path);
  if (!out) throw DataError(fmt::format("{}: cannot write the QP file", path.string()));
  out << j.dump(1) << "\n";
  if (!out) throw DataError(fmt::format("{}: write failed", path.string()));
}

namespace {
QpFile readQpJson(const std::filesystem::path& path);
}  // namespace

QpFile readQpFile(const std::filesystem::path& path) {
  // The JSON library throws its own errors for what it cannot represent (a number beyond
  // double's range, a key of the wrong type read with a default): said against the file.
  try {
    return readQpJson(path);
  } catch (const json::exception& e) {
    throw DataError(fmt::format("{}: {}", path.string(), e.what()));
  }
}

namespace {
QpFile readQpJson(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw DataError(fmt::format("{}: cannot open the QP file", file));
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw DataError(fmt::format("{}: not valid JSON: {}", file, e.what()));
  }
  Reader r{file};
  if (!j.is_object() || j.value("format", "") != "mrqp-qp")
    throw DataError(
        fmt::format("{}: not an mrqp QP file (expected \"format\": \"mrqp-qp\")", file));
  if (j.value("version", 0) != 1)
    r.fail("version", fmt::format("unsupported version {} (this mrqp reads version 1)",
                                  j.value("version", 0)));
  auto size = [&](const char* key) {
    const json& v = r.at(j, key);
    if (!v.is_number_integer() || v.get<long>() < 0) r.fail(key, "expected a non-negative integer");
    return static_cast<Eigen::Index>(v.get<long>());
  };
  const Eigen::Index n = size("n"), me = size("me"), mi = size("mi");
  QpFile f;
  f.comment = j.value("comment", "");
  QpProblem& p = f.problem;
  p.H = r.mat(j, "H", n, n);
  p.g = r.vec(j, "g", n);
  p.A = r.mat(j, "A", me, n);
  p.b = r.vec(j, "b", me);
  p.C = r.mat(j, "C", mi, n);
  p.l = r.vec(j, "l", mi);
  p.u = r.vec(j, "u", mi);
  p.xl = r.vec(j, "xl", n);
  p.xu = r.vec(j, "xu", n);
  f.description.variables = r.names(j, "variables", static_cast<std::size_t>(n));
  f.description.equalities = r.names(j, "equalities", static_cast<std::size_t>(me));
  f.description.inequalities = r.names(j, "inequalities", static_cast<std::size_t>(mi));
  f.description.lowerBounds = r.names(j, "lower_bound_sources", static_cast<std::size_t>(n));
  f.description.upperBounds = r.names(j, "upper_bound_sources", static_cast<std::size_t>(n));
  if (j.contains("solution")) {
    const json& s = j.at("solution");
    QpSolution sol;
    sol.status = statusFromString(r, s.value("status", ""));
    sol.objective = r.num(r.at(s, "objective"), "solution.objective");
    sol.iterations = s.value("iterations", 0);
    sol.x = r.vec(s, "x", n);
    sol.yEq = r.vec(s, "y_eq", me);
    sol.yIneq = r.vec(s, "y_ineq", mi);
    sol.yBound = r.vec(s, "y_bound", n);
    f.solution = sol;
  }
  return f;
}
}  // namespace

}  // namespace mrqp
