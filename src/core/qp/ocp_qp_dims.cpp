#include "cmpcc/qp/ocp_qp_dims.hpp"

#include <stdexcept>
#include <string>

namespace cmpcc {

OcpQpDims::OcpQpDims(int horizon, int state_size, int input_size) : N(horizon) {
  if (horizon < 1) {
    throw std::invalid_argument("OcpQpDims: horizon N must be >= 1, got " +
                                std::to_string(horizon));
  }
  const auto stages = static_cast<std::size_t>(horizon) + 1;
  nx.assign(stages, state_size);
  nu.assign(stages, input_size);
  nu.back() = 0;
  nbx.assign(stages, 0);
  nbu.assign(stages, 0);
  ng.assign(stages, 0);
  ns.assign(stages, 0);
  validate();
}

void OcpQpDims::validate() const {
  if (N < 1) throw std::invalid_argument("OcpQpDims: N must be >= 1, got " + std::to_string(N));
  const auto stages = static_cast<std::size_t>(N) + 1;
  const std::pair<const char*, const std::vector<int>*> fields[] = {
      {"nx", &nx}, {"nu", &nu}, {"nbx", &nbx}, {"nbu", &nbu}, {"ng", &ng}, {"ns", &ns}};
  for (const auto& [name, values] : fields) {
    if (values->size() != stages) {
      throw std::invalid_argument("OcpQpDims: " + std::string(name) + " has " +
                                  std::to_string(values->size()) +
                                  " entries, expected N + 1 = " + std::to_string(stages));
    }
    for (std::size_t k = 0; k < stages; ++k) {
      if ((*values)[k] < 0) {
        throw std::invalid_argument("OcpQpDims: " + std::string(name) + "[" + std::to_string(k) +
                                    "] = " + std::to_string((*values)[k]) + " is negative");
      }
    }
  }
  auto fail = [](const std::string& what, std::size_t k, int value) {
    throw std::invalid_argument("OcpQpDims: " + what + " at stage " + std::to_string(k) +
                                " (value " + std::to_string(value) + ")");
  };
  if (nu[stages - 1] != 0) fail("nu[N] must be 0", stages - 1, nu[stages - 1]);
  if (nbx[0] != 0) fail("nbx[0] must be 0 because x_0 is fixed", 0, nbx[0]);
  for (std::size_t k = 0; k < stages; ++k) {
    if (nx[k] < 1) fail("nx must be >= 1", k, nx[k]);
    if (nbx[k] > nx[k]) fail("nbx exceeds nx", k, nbx[k]);
    if (nbu[k] > nu[k]) fail("nbu exceeds nu", k, nbu[k]);
    if (ns[k] > ng[k]) fail("ns exceeds ng", k, ns[k]);
    if (k + 1 < stages && nu[k] < 1) fail("nu must be >= 1 before the last stage", k, nu[k]);
  }
}

int OcpQpDims::variableCount() const {
  int count = 0;
  for (int k = 0; k <= N; ++k) count += (k > 0 ? nx[k] : 0) + nu[k];
  return count;
}

}  // namespace cmpcc
