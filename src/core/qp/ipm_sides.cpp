// Side bookkeeping: a side refers to one entry of its stage's segment [x; u; g] (g = general row
// values), so gathering a_i'w and scattering sum_i c_i a_i are single indexed loops over the
// stage's sides whatever their kind (box or row). Both work one stage at a time on a scratch
// segment, called by the stage loops that consume them: a pass over every stage's buffer (and
// a memset of all of it) would stream the whole horizon through the cache once more. Row sums and
// the transposed products run over the rows' nonzeros with register accumulators: a sum through
// memory stalls on every nonzero (store-to-load forwarding).

#include "ipm_kernel.hpp"

#include <cstring>

namespace cmpcc::detail {

template <int NX, int NU>
void IpmKernel<NX, NU>::gatherStage(int k, bool step) {
  const int nx = dims_.nx[k], nu = dims_.nu[k];
  double* seg = stage_values_.data();
  Eigen::Map<VecX>(seg, nx) = step ? dx_[k] : x_[k];
  if (nu > 0) Eigen::Map<VecU>(seg + nx, nu) = step ? du_[k] : u_[k];
  double* g = seg + nx + nu;
  // Row by row, summed in a register (a sum through memory stalls on every nonzero). Every row
  // a side refers to has a span (loadProblem), so no entry of g is left from another stage.
  const Nonzero* nz = row_nonzeros_.data(k);
  for (const Span& r : row_spans_.stage(k)) {
    double v = 0.0;
    for (int e = r.begin; e < r.end; ++e) v += nz[e].value * seg[nz[e].col];
    g[r.index] = v;
  }
  const int* f = flat_.data();
  double* gathered = gathered_.data();
  const auto stage = static_cast<std::size_t>(k);
  for (int i = hard_begin_[stage]; i < hard_begin_[stage + 1]; ++i) gathered[i] = seg[f[i]];
  for (int i = soft_begin_[stage]; i < soft_begin_[stage + 1]; ++i) gathered[i] = seg[f[i]];
}

template <int NX, int NU>
void IpmKernel<NX, NU>::gatherSides(bool step) {
  for (int k = 0; k <= N_; ++k) gatherStage(k, step);
}

template <int NX, int NU>
const double* IpmKernel<NX, NU>::scatterStage(int k, bool rows) {
  const auto stage = static_cast<std::size_t>(k);
  double* seg = stage_sums_.data();
  std::memset(
      seg, 0,
      sizeof(double) * static_cast<std::size_t>(stage_offset_[stage + 1] - stage_offset_[stage]));
  // The hard sides, then the soft ones: each entry sums its terms in the order of the side list.
  const int* f = flat_.data();
  const double* c = scatter_coefficient_.data();
  for (int i = hard_begin_[stage]; i < hard_begin_[stage + 1]; ++i) seg[f[i]] += c[i];
  for (int i = soft_begin_[stage]; i < soft_begin_[stage + 1]; ++i) seg[f[i]] += c[i];
  if (!rows) return seg;
  const double* g = seg + dims_.nx[k] + dims_.nu[k];
  // Column by column over the column-ordered copy of the nonzeros (register sums).
  const Nonzero* nz = column_nonzeros_.data(k);
  for (const Span& col : column_spans_.stage(k)) {
    double v = seg[col.index];
    for (int e = col.begin; e < col.end; ++e) v += nz[e].value * g[nz[e].row];
    seg[col.index] = v;
  }
  return seg;
}

// The two kernels IpmWorkspace instantiates.
template void IpmKernel<12, 4>::gatherStage(int k, bool step);
template void IpmKernel<12, 4>::gatherSides(bool step);
template const double* IpmKernel<12, 4>::scatterStage(int k, bool rows);
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::gatherStage(int k, bool step);
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::gatherSides(bool step);
template const double* IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::scatterStage(int k, bool rows);

}  // namespace cmpcc::detail
