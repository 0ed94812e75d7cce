#include "components/ocp/qp_json.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace hitch::ocp {
namespace {
using Json = nlohmann::json;
constexpr int kNx = 6;
constexpr int kNu = 2;
constexpr const char* kFormat = "hitch.bench.ocp_qp/1";

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

template <typename Matrix>
void read_matrix(const Json& stage, const char* key, int k, Matrix& out) {
  const Json& rows = stage.at(key);
  if (!rows.is_array() || static_cast<int>(rows.size()) != out.rows()) {
    fail(std::string("stage ") + std::to_string(k) + ": " + key + " must have " +
         std::to_string(out.rows()) + " rows");
  }
  for (int i = 0; i < out.rows(); ++i) {
    const Json& row = rows[static_cast<std::size_t>(i)];
    if (!row.is_array() || static_cast<int>(row.size()) != out.cols()) {
      fail(std::string("stage ") + std::to_string(k) + ": " + key + " row " + std::to_string(i) +
           " must have " + std::to_string(out.cols()) + " columns");
    }
    for (int j = 0; j < out.cols(); ++j) out(i, j) = row[static_cast<std::size_t>(j)].get<double>();
  }
}

template <typename Vector>
void read_vector(const Json& stage, const char* key, int k, Vector& out) {
  const Json& v = stage.at(key);
  if (!v.is_array() || static_cast<int>(v.size()) != out.size()) {
    fail(std::string("stage ") + std::to_string(k) + ": " + key + " must have " +
         std::to_string(out.size()) + " entries");
  }
  for (int i = 0; i < out.size(); ++i) out[i] = v[static_cast<std::size_t>(i)].get<double>();
}

// Writes bounds lb/ub[idx] into the full-size vectors lower/upper.
template <typename Vector>
void read_bounds(const Json& stage, const char* idx_key, const char* lb_key, const char* ub_key,
                 int k, Vector& lower, Vector& upper) {
  const Json& idx = stage.at(idx_key);
  const Json& lb = stage.at(lb_key);
  const Json& ub = stage.at(ub_key);
  if (!idx.is_array() || !lb.is_array() || !ub.is_array() || lb.size() != idx.size() ||
      ub.size() != idx.size()) {
    fail(std::string("stage ") + std::to_string(k) + ": " + idx_key + ", " + lb_key + " and " +
         ub_key + " must be arrays of one length");
  }
  for (std::size_t i = 0; i < idx.size(); ++i) {
    const int j = idx[i].get<int>();
    if (j < 0 || j >= lower.size()) {
      fail(std::string("stage ") + std::to_string(k) + ": " + idx_key + " entry " +
           std::to_string(j) + " out of range");
    }
    lower[j] = lb[i].get<double>();
    upper[j] = ub[i].get<double>();
  }
}

OcpQp<kNx, kNu> parse(const Json& doc) {
  if (doc.value("format", std::string()) != kFormat) fail(std::string("format is not ") + kFormat);
  const int horizon = doc.at("N").get<int>();
  if (horizon < 1) fail("N must be at least 1");
  const Json& stages = doc.at("stages");
  const Json& nx = doc.at("nx");
  const Json& nu = doc.at("nu");
  const auto count = static_cast<std::size_t>(horizon) + 1;
  if (!stages.is_array() || stages.size() != count || nx.size() != count || nu.size() != count) {
    fail("stages, nx and nu must have N + 1 entries");
  }
  OcpQp<kNx, kNu> qp(horizon);
  for (int k = 0; k <= horizon; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const int expected_nu = k < horizon ? kNu : 0;
    if (nx[kk].get<int>() != kNx || nu[kk].get<int>() != expected_nu) {
      fail("stage " + std::to_string(k) + ": expected nx = 6 and nu = " + std::to_string(expected_nu));
    }
    const Json& stage = stages[kk];
    auto& s = qp.stages[kk];
    read_matrix(stage, "Q", k, s.Q);
    read_vector(stage, "q", k, s.q);
    if (k < horizon) {
      read_matrix(stage, "R", k, s.R);
      read_matrix(stage, "S", k, s.S);
      read_vector(stage, "r", k, s.r);
      read_matrix(stage, "A", k, s.A);
      read_matrix(stage, "B", k, s.B);
      read_vector(stage, "b", k, s.b);
      read_bounds(stage, "idxbu", "lbu", "ubu", k, s.lbu, s.ubu);
    }
    if (k == 0) {
      QpStage<kNx, kNu>::VecX lower = QpStage<kNx, kNu>::VecX::Constant(-kInfinity);
      QpStage<kNx, kNu>::VecX upper = QpStage<kNx, kNu>::VecX::Constant(kInfinity);
      read_bounds(stage, "idxbx", "lbx", "ubx", k, lower, upper);
      if (!(lower.array() == upper.array()).all()) {
        fail("stage 0: idxbx must fix every state (lbx = ubx) to give the initial state");
      }
      qp.initial_state_fixed = true;
      qp.initial_state = lower;
    } else {
      read_bounds(stage, "idxbx", "lbx", "ubx", k, s.lbx, s.ubx);
    }
  }
  return qp;
}
}  // namespace

ReferenceQpFile parse_reference_qp_json(const std::string& text) {
  ReferenceQpFile result;
  try {
    result.qp.emplace(parse(Json::parse(text)));
  } catch (const std::exception& e) {
    result.qp.reset();
    result.error = e.what();
  }
  return result;
}

ReferenceQpFile read_reference_qp_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return {std::nullopt, "cannot open " + path};
  std::ostringstream text;
  text << in.rdbuf();
  ReferenceQpFile result = parse_reference_qp_json(text.str());
  if (!result.qp) result.error = path + ": " + result.error;
  return result;
}

}  // namespace hitch::ocp
