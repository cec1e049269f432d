// Side bookkeeping: every stage owns the segment [x; u; g] (g = general row values) of a flat
// buffer, and a side refers to one entry of it, so gathering a_i'w and scattering sum_i c_i a_i
// are single indexed loops over the sides whatever their kind (box or row). Row sums and the
// transposed products run over the rows' nonzeros with register accumulators: a sum through
// memory stalls on every nonzero (store-to-load forwarding).

#include "ipm_kernel.hpp"

#include <cstring>

namespace cmpcc::detail {

template <int NX, int NU>
void IpmKernel<NX, NU>::gatherSides(bool step) {
  double* w = stage_buffer_.data();
  for (int k = 0; k <= N_; ++k) {
    const int nx = dims_.nx[k], nu = dims_.nu[k];
    double* seg = w + stage_offset_[static_cast<std::size_t>(k)];
    Eigen::Map<VecX>(seg, nx) = step ? dx_[k] : x_[k];
    if (nu > 0) Eigen::Map<VecU>(seg + nx, nu) = step ? du_[k] : u_[k];
    double* g = seg + nx + nu;
    for (int i = 0; i < dims_.ng[k]; ++i) g[i] = 0.0;
    // Row by row, summed in a register (a sum through memory stalls on every nonzero).
    const Nonzero* nz = row_nonzeros_[k].data();
    for (const Span& r : row_spans_[k]) {
      double v = 0.0;
      for (int e = r.begin; e < r.end; ++e) v += nz[e].value * seg[nz[e].col];
      g[r.index] = v;
    }
  }
  const int* f = flat_.data();
  for (int i = 0; i < m_; ++i) gathered_(i) = w[f[i]];
}

template <int NX, int NU>
void IpmKernel<NX, NU>::scatterSides(bool rows) {
  double* acc = stage_accumulator_.data();
  std::memset(acc, 0, sizeof(double) * static_cast<std::size_t>(stage_accumulator_.size()));
  const int* f = flat_.data();
  for (int i = 0; i < m_; ++i) acc[f[i]] += scatter_coefficient_(i);
  if (!rows) return;
  for (int k = 0; k <= N_; ++k) {
    double* seg = acc + stage_offset_[static_cast<std::size_t>(k)];
    const double* g = seg + dims_.nx[k] + dims_.nu[k];
    // Column by column over the column-ordered copy of the nonzeros (register sums).
    const Nonzero* nz = column_nonzeros_[k].data();
    for (const Span& c : column_spans_[k]) {
      double v = seg[c.index];
      for (int e = c.begin; e < c.end; ++e) v += nz[e].value * g[nz[e].row];
      seg[c.index] = v;
    }
  }
}

// The two kernels IpmWorkspace instantiates.
template void IpmKernel<12, 4>::gatherSides(bool step);
template void IpmKernel<12, 4>::scatterSides(bool rows);
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::gatherSides(bool step);
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::scatterSides(bool rows);

}  // namespace cmpcc::detail
