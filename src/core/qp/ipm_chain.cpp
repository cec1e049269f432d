// The integrator-chain path (docs/solver.md, "Integrator-chain path"): dynamics declared to be four
// identical unit upper-triangular 3x3 chains, worked in the derivative-major state order where
// A = A3 (x) I_4 and B = b3 (x) I_4, so every product with A, A', B, B' in the Riccati stage
// is a combination of contiguous 4-blocks (vectorised, half the multiply-adds of the nonzero
// lists). Only the dynamics are special; Q, S, R, rows and boxes stay general.

#include "ipm_kernel.hpp"

#include "dense_cholesky.hpp"

namespace cmpcc::detail {

template <int NX, int NU>
void IpmKernel<NX, NU>::loadChainCoefficients(const OcpQp& qp) {
  for (int k = 0; k < N_; ++k) {
    const Eigen::MatrixXd& A = qp.A[k];
    const Eigen::MatrixXd& B = qp.B[k];
    chain_[static_cast<std::size_t>(k)] = {A(0, 1), A(0, 2), A(1, 2), B(0, 0), B(1, 0), B(2, 0)};
  }
}

template <int NX, int NU>
bool IpmKernel<NX, NU>::chainRiccatiStage(int k) {
  if constexpr (NX != 12 || NU != 4) {
    return false;
  } else {
    const Chain& c = chain_[static_cast<std::size_t>(k)];
    const MatXX& P1 = P_[k + 1];
    const auto P0c = P1.template middleCols<4>(0);
    const auto P1c = P1.template middleCols<4>(4);
    const auto P2c = P1.template middleCols<4>(8);
    MatXU& PB = PB_[static_cast<std::size_t>(scratchStage(k))];
    PB.noalias() = c.b0 * P0c + c.b1 * P1c + c.b2 * P2c;
    auto& L = L_[k];
    L.noalias() = Rt_[static_cast<std::size_t>(scratchStage(k))] +
                  c.b0 * PB.template middleRows<4>(0) + c.b1 * PB.template middleRows<4>(4) +
                  c.b2 * PB.template middleRows<4>(8);
    auto& Wt = Wt_[k];
    if (zero_cross_block_[static_cast<std::size_t>(k)]) {
      Wt.setZero();
    } else {
      Wt = St_[static_cast<std::size_t>(scratchStage(k))].transpose();
    }
    const auto B0r = PB.template middleRows<4>(0);
    const auto B1r = PB.template middleRows<4>(4);
    const auto B2r = PB.template middleRows<4>(8);
    Wt.template middleRows<4>(0) += B0r;
    Wt.template middleRows<4>(4) += c.a01 * B0r + B1r;
    Wt.template middleRows<4>(8) += c.a02 * B0r + c.a12 * B1r + B2r;
    if (!factorRbar(k)) return false;
    lowerSolveColumnsInPlace(L, cholesky_reciprocal_diagonal_[k], Wt);
    if (k == 0) return true;
    MatXX& G = PA_[static_cast<std::size_t>(scratchStage(k))];
    G.template middleCols<4>(0) = P0c;
    G.template middleCols<4>(4) = c.a01 * P0c + P1c;
    G.template middleCols<4>(8) = c.a02 * P0c + c.a12 * P1c + P2c;
    // P_k = Q~ + A'G - W'W on the lower block triangle (block rows of A'G: [G0; a01 G0 + G1;
    // a02 G0 + a12 G1 + G2]), then the upper blocks mirrored.
    MatXX& P = P_[k];
    P.template block<4, 4>(0, 0) += G.template block<4, 4>(0, 0);
    P.template block<4, 8>(4, 0) +=
        c.a01 * G.template block<4, 8>(0, 0) + G.template block<4, 8>(4, 0);
    P.template block<4, 12>(8, 0) += c.a02 * G.template block<4, 12>(0, 0) +
                                     c.a12 * G.template block<4, 12>(4, 0) +
                                     G.template block<4, 12>(8, 0);
    for (int bj = 0; bj < 3; ++bj) {
      const auto Wj = Wt.template middleRows<4>(4 * bj);
      for (int bi = bj; bi < 3; ++bi) {
        P.template block<4, 4>(4 * bi, 4 * bj).noalias() -=
            Wt.template middleRows<4>(4 * bi).lazyProduct(Wj.transpose());
      }
    }
    for (int bj = 0; bj < 3; ++bj) {
      for (int bi = bj + 1; bi < 3; ++bi) {
        P.template block<4, 4>(4 * bj, 4 * bi) = P.template block<4, 4>(4 * bi, 4 * bj).transpose();
      }
    }
    return true;
  }
}

// The two kernels IpmWorkspace instantiates.
template void IpmKernel<12, 4>::loadChainCoefficients(const OcpQp& qp);
template bool IpmKernel<12, 4>::chainRiccatiStage(int k);
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::loadChainCoefficients(const OcpQp& qp);
template bool IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::chainRiccatiStage(int k);

}  // namespace cmpcc::detail
