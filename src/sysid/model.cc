#include "cvarl/sysid/model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdint>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"
#include "cvarl/core/printable.h"

namespace cvarl::sysid {

using nlohmann::json;

Eigen::VectorXd centred_past(const Model& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                             long t) {
  const Eigen::Index m = model.m, q = model.q, l = model.l;
  Eigen::VectorXd p(l * (m + q));
  for (Eigen::Index i = 1; i <= l; ++i) {
    if (m > 0) p.segment((i - 1) * m, m) = u.row(t - i).transpose() - model.u_mean;
    p.segment(l * m + (i - 1) * q, q) = y.row(t - i).transpose() - model.y_mean;
  }
  return p;
}

Eigen::VectorXd window_state(const Model& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                             long t) {
  return model.state_map * centred_past(model, u, y, t);
}

double spectral_radius(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) return 0.0;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(A, /*computeEigenvectors=*/false);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

namespace {

// Bounds on what a model file may ask for: identify tries l <= 200 and
// n <= l q; these leave room for hand-written models while keeping a small
// file from asking for gigabytes.
constexpr int kMaxLag = 1000;
constexpr int kMaxOrder = 10000;
constexpr double kMaxStateMapEntries = 5e7;

json matrix_to_json(const Eigen::MatrixXd& a) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < a.cols(); ++c) row.push_back(a(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

json vector_to_json(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

double number(const json& v, const std::string& source, const std::string& key) {
  if (!v.is_number()) json_fail(source, key, "expected a number, found " + printable(v.dump()));
  double x = v.get<double>();
  if (!std::isfinite(x)) json_fail(source, key, "non-finite value");
  return x;
}

const json& required(const json& j, const std::string& source, const std::string& key) {
  auto it = j.find(key);
  if (it == j.end()) throw InputError(source + ": missing key '" + key + "'");
  return *it;
}

int integer(const json& j, const std::string& source, const std::string& key, int min, int max) {
  const json& v = required(j, source, key);
  bool ok = false;
  if (v.is_number_unsigned()) {  // nlohmann keeps non-negative integers unsigned
    ok = v.get<std::uint64_t>() >= static_cast<std::uint64_t>(min) &&
         v.get<std::uint64_t>() <= static_cast<std::uint64_t>(max);
  } else if (v.is_number_integer()) {
    ok = v.get<std::int64_t>() >= min && v.get<std::int64_t>() <= max;
  }
  if (!ok) {
    json_fail(source, key,
              "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                  "], found " + printable(v.dump()));
  }
  return static_cast<int>(v.get<std::int64_t>());
}

Eigen::MatrixXd matrix(const json& v, const std::string& source, const std::string& key,
                       Eigen::Index rows, Eigen::Index cols) {
  const std::string shape = std::to_string(rows) + "x" + std::to_string(cols);
  if (!v.is_array() || static_cast<Eigen::Index>(v.size()) != rows) {
    json_fail(source, key,
              "expected a " + shape + " matrix (a list of " + std::to_string(rows) + " rows)");
  }
  // Every row's length is checked before anything is allocated, so the size
  // of the matrix is bounded by the size of the file.
  for (Eigen::Index r = 0; r < rows; ++r) {
    const json& row = v[static_cast<std::size_t>(r)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols) {
      json_fail(source, key,
                "expected a " + shape + " matrix; row " + std::to_string(r) + " does not have " +
                    std::to_string(cols) + " numbers");
    }
  }
  Eigen::MatrixXd a(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const json& row = v[static_cast<std::size_t>(r)];
    for (Eigen::Index c = 0; c < cols; ++c) {
      a(r, c) = number(row[static_cast<std::size_t>(c)], source, key);
    }
  }
  return a;
}

Eigen::VectorXd vector(const json& v, const std::string& source, const std::string& key) {
  if (!v.is_array()) json_fail(source, key, "expected a list of numbers");
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    out(static_cast<Eigen::Index>(i)) = number(v[i], source, key);
  return out;
}

std::vector<std::string> names(const json& j, const std::string& source, const std::string& key,
                               int count, const std::string& stem) {
  std::vector<std::string> out;
  auto it = j.find(key);
  if (it == j.end()) {
    for (int i = 1; i <= count; ++i) out.push_back(stem + std::to_string(i));
    return out;
  }
  if (!it->is_array() || static_cast<int>(it->size()) != count) {
    json_fail(source, key, "expected a list of " + std::to_string(count) + " names");
  }
  for (const auto& s : *it) {
    if (!s.is_string()) json_fail(source, key, "expected strings");
    out.push_back(s.get<std::string>());
  }
  return out;
}

}  // namespace

json model_to_json(const Model& model) {
  json j;
  j["l"] = model.l;
  j["n"] = model.n;
  j["m"] = model.m;
  j["q"] = model.q;
  j["A"] = matrix_to_json(model.A);
  j["B"] = matrix_to_json(model.B);
  j["C"] = matrix_to_json(model.C);
  j["D"] = matrix_to_json(model.D);
  j["K"] = matrix_to_json(model.K);
  if (model.R.size() > 0) j["R"] = matrix_to_json(model.R);
  j["u_mean"] = vector_to_json(model.u_mean);
  j["y_mean"] = vector_to_json(model.y_mean);
  j["state_map"] = matrix_to_json(model.state_map);
  j["input_names"] = model.input_names;
  j["output_names"] = model.output_names;
  j["log_det_R"] = model.log_det_R;
  j["aic"] = model.aic;
  return j;
}

Model model_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source + ": expected a JSON object with the model keys");
  // A misspelt optional key would silently give its default: refuse it.
  static const char* const kKeys[] = {
      "l",         "n",      "m",         "q",           "A",
      "B",         "C",      "D",         "K",           "R",
      "u_mean",    "y_mean", "state_map", "input_names", "output_names",
      "log_det_R", "aic"};
  for (const auto& item : j.items()) {
    if (std::find(std::begin(kKeys), std::end(kKeys), item.key()) == std::end(kKeys)) {
      json_fail(source, printable(item.key()), "unknown key");
    }
  }
  Model model;
  model.l = integer(j, source, "l", 1, kMaxLag);
  model.n = integer(j, source, "n", 0, kMaxOrder);
  model.u_mean = vector(required(j, source, "u_mean"), source, "u_mean");
  model.y_mean = vector(required(j, source, "y_mean"), source, "y_mean");
  model.m = static_cast<int>(model.u_mean.size());
  model.q = static_cast<int>(model.y_mean.size());
  if (model.q == 0) json_fail(source, "y_mean", "the model needs at least one output");
  for (const char* key : {"m", "q"}) {
    auto it = j.find(key);
    int expect = key[0] == 'm' ? model.m : model.q;
    if (it != j.end() && (!it->is_number_integer() || it->get<std::int64_t>() != expect)) {
      json_fail(
          source, key,
          std::string("does not match the length of ") + (key[0] == 'm' ? "u_mean" : "y_mean"));
    }
  }
  const Eigen::Index n = model.n, m = model.m, q = model.q, l = model.l;
  model.A = matrix(required(j, source, "A"), source, "A", n, n);
  model.B = matrix(required(j, source, "B"), source, "B", n, m);
  model.C = matrix(required(j, source, "C"), source, "C", q, n);
  model.D = matrix(required(j, source, "D"), source, "D", q, m);
  model.K = matrix(required(j, source, "K"), source, "K", n, q);
  if (j.contains("R")) model.R = matrix(j["R"], source, "R", q, q);
  // A default state map is allocated from l alone: bound it.
  if (static_cast<double>(n) * static_cast<double>(l) * static_cast<double>(m + q) >
      kMaxStateMapEntries) {
    json_fail(source, "l",
              "a state map of n x l(m+q) = " + std::to_string(n) + " x " +
                  std::to_string(l * (m + q)) + " coefficients is too large");
  }
  if (j.contains("state_map")) {
    model.state_map = matrix(j["state_map"], source, "state_map", n, l * (m + q));
  } else {
    model.state_map = Eigen::MatrixXd::Zero(n, l * (m + q));
  }
  model.input_names = names(j, source, "input_names", model.m, "u");
  model.output_names = names(j, source, "output_names", model.q, "y");
  if (j.contains("log_det_R")) model.log_det_R = number(j["log_det_R"], source, "log_det_R");
  if (j.contains("aic")) model.aic = number(j["aic"], source, "aic");
  return model;
}

void save_model(const Model& model, const std::filesystem::path& path) {
  write_file_atomic(path, model_to_json(model).dump(1) + "\n");
}

Model parse_model(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(source + ": not valid JSON at byte " + std::to_string(e.byte) + ": " +
                     printable(e.what(), 200));
  } catch (const json::exception& e) {
    // out_of_range.406: a number too large for a double ("1e999").
    throw InputError(source + ": not a valid model file: " + printable(e.what(), 200));
  }
  return model_from_json(j, source);
}

Model load_model(const std::filesystem::path& path) {
  return parse_model(read_text_file(path), path.string());
}

}  // namespace cvarl::sysid
