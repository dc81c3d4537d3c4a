// The riccati IPM's factorisation of the condensed KKT system: the barrier weights folded into
// each stage's Hessian and the square-root Riccati recursion over the horizon.
#include "solvers/riccati/ipm.hpp"

#include <algorithm>
#include <cmath>

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {
namespace {

/// M += G' diag(d_eff) G on the nonzero columns of G (lower triangle and diagonal only).
void add_row_weights(const StageWork& S, StateMatrix& M) {
  if (S.t.size() == 0) return;
  for (int b = 0; b < S.n_g_cols; ++b) {
    const int j = S.g_cols[b];
    for (int a = 0; a <= b; ++a) {
      const int i = S.g_cols[a];
      double v = 0.0;
      for (Eigen::Index r = 0; r < S.t.size(); ++r) v += S.Gc(r, a) * S.d_eff(r) * S.Gc(r, b);
      M(j, i) += v;
    }
  }
}

}  // namespace

bool RiccatiIpm::factorize(const OcpQp& qp) {
  // Square-root Riccati recursion (as in HPIPM): with P_{k+1} = U'U (U upper triangular, the
  // transpose of the Cholesky factor), stage k's Hessian over (w, x), w = T' u the input in the
  // basis T = [null(E) range(E')], is
  //   M = [T'(R~ + B'PB)T  T'(S~ + B'PA); .  Q~ + A'PA] = RSQ + Y'Y,  Y = U [B T  A],
  // whose Cholesky factor [Lv 0; Lxv U_k'] gives P_k = U_k'U_k directly: every P_k is PSD by
  // construction, however large the barrier weights (lam / t up to 1e16) get. The inputs fixed
  // by the equality (the range(E') part of w) are taken out of M (unit pivot, no coupling) and
  // enter the vector pass as a known offset. R~, S~, Q~ are R, 0, Q plus the bounds' barrier
  // weights and the general rows' condensed weights D' d D, D' d G, G' d G.
  // All products are between small fixed-size blocks: lazyProduct evaluates them coefficient-
  // wise, where Eigen's default for sizes above 8 would pack them for its blocked GEMM kernel.
  //
  // Condensed barrier weights of the general rows (effective weight for soft rows).
  for (int k = 0; k <= N_; ++k) {
    StageWork& S = stages_[k];
    for (int i = 0; i < S.t.size(); ++i) {
      if (S.soft_mask(i) > 0.0) {
        const bool on = S.lam(i) > 0.0 && S.lam_s(i) > 0.0;  // off only for the LQR start
        S.d_eff(i) = on ? 1.0 / (S.t(i) / S.lam(i) + S.s(i) / S.lam_s(i)) : 0.0;
      } else {
        S.d_eff(i) = S.lam(i) / S.t(i);
      }
    }
  }

  // Everything of a stage's Hessian that does not depend on the cost-to-go, for every stage
  // first: the recursion below then carries only the work that has to wait for P_{k+1}.
  for (int k = 0; k < N_; ++k) {
    const Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    const int ng = static_cast<int>(S.t.size());
    const bool eq = S.nz < kInputs;
    // R~ (Ht) and S~ (St, only when D has a nonzero column). Only the nonzero columns of D
    // and G enter the products.
    S.Ht = st.R;
    S.Ht.diagonal() += set_bound_weight(S.ul) + set_bound_weight(S.uu);
    const bool cross = S.cross = ng > 0 && S.n_d_cols > 0;
    if (cross) {
      S.DD = S.d_eff.asDiagonal() * S.Dc;
      for (int a = 0; a < S.n_d_cols; ++a) {
        const int i = S.d_cols[a];
        for (int b = 0; b < S.n_d_cols; ++b) S.Ht(i, S.d_cols[b]) += S.DD.col(a).dot(S.Dc.col(b));
      }
      S.St.setZero();
      for (int a = 0; a < S.n_d_cols; ++a) {
        const int i = S.d_cols[a];
        for (int b = 0; b < S.n_g_cols; ++b) S.St(i, S.g_cols[b]) = S.DD.col(a).dot(S.Gc.col(b));
      }
    } else {
      S.St.setZero();
    }
    if (eq) {
      const InputSquare HT = S.Ht.lazyProduct(S.T);
      S.Mww0.noalias() = S.T.transpose().lazyProduct(HT);
    } else {
      S.Mww0 = S.Ht;
    }
    // Inputs fixed by the equality: unit pivot, no coupling.
    for (int j = S.nz; j < kInputs; ++j) {
      S.Mww0.row(j).setZero();
      S.Mww0.col(j).setZero();
      S.Mww0(j, j) = 1.0;
    }
    if (k == 0) {
      set_bound_weight(S.xl);  // masked out at k = 0: zero weights
      set_bound_weight(S.xu);
      continue;
    }
    S.Qt = st.Q;
    S.Qt.diagonal() += set_bound_weight(S.xl) + set_bound_weight(S.xu);
    add_row_weights(S, S.Qt);
  }

  // Terminal stage: P_N = Q_N + barrier terms (+ 2 lam_T P + (lam_T / t_T) grad grad').
  {
    const Stage& st = qp.stages[N_];
    StageWork& SN = stages_[N_];
    StateMatrix PN = st.Q;
    PN.diagonal() += set_bound_weight(SN.xl) + set_bound_weight(SN.xu);
    set_bound_weight(SN.ul);  // no inputs at k = N: zero weights
    set_bound_weight(SN.uu);
    add_row_weights(SN, PN);
    if (terminal_.active) {
      PN += (2.0 * terminal_.lam) * qp.terminal.P;
      PN.noalias() += ((terminal_.lam / terminal_.t) * terminal_.grad) * terminal_.grad.transpose();
    }
    if (!PN.allFinite() || !psd_cholesky_upper(PN, SN.U)) return false;
  }

  for (int k = N_ - 1; k >= 0; --k) {
    StageWork& S = stages_[k];
    const StateMatrix& Un = stages_[k + 1].U;
    const int nz = S.nz;
    const bool cross = S.cross, eq = nz < kInputs;

    // Y = U_{k+1} [B T  A] = [Yw Yx] and M = RSQ + Y'Y in blocks: Mww (free inputs), Mxw,
    // Mxx. Yx = U A takes only A's nonzeros (column axpys). All other products are fixed-size
    // column dots (U is upper triangular with zeros below). At k = 0 the state blocks are not
    // needed (dx_0 = 0).
    InputMatrix Yw;
    Yw.noalias() = Un.lazyProduct(S.BT);
    InputSquare Mww = S.Mww0;
    for (int j = 0; j < nz; ++j) {
      for (int i = j; i < nz; ++i) Mww(i, j) += Yw.col(i).dot(Yw.col(j));
    }
    if (!Mww.allFinite()) return false;
    // The fixed inputs (nz..) are unit pivots without coupling: already their own factor.
    S.Lv = Mww;
    if (!psd_cholesky<kInputs>(S.Lv, kInputs, nz)) {
      // Rounding can cost a positive definite input block (condition 1e16 near convergence) its
      // last pivot: retry once with a relative shift; an indefinite R still fails.
      S.Lv = Mww;
      S.Lv.diagonal().array() += 1e-12 * Mww.diagonal().cwiseAbs().maxCoeff();
      if (!psd_cholesky<kInputs>(S.Lv, kInputs)) return false;
    }
    // Lvi = Lv^-1 (lower triangular, column by column; the fixed inputs' block is the identity).
    S.Lvi.setZero();
    for (int j = 0; j < kInputs; ++j) S.Lvi(j, j) = 1.0 / S.Lv(j, j);  // independent divisions
    for (int j = 0; j < nz; ++j) {
      for (int i = j + 1; i < nz; ++i) {
        double v = 0.0;
        for (int l = j; l < i; ++l) v += S.Lv(i, l) * S.Lvi(l, j);
        S.Lvi(i, j) = -v * S.Lvi(i, i);
      }
    }
    if (k == 0) continue;

    const SparseStateMatrix& A = S.As;
    StateMatrix Yx;
    for (int j = 0; j < kStates; ++j) {
      auto y = Yx.col(j);
      y.setZero();
      for (int p = A.start[j]; p < A.start[j + 1]; ++p) y += A.val[p] * Un.col(A.row[p]);
    }
    // Mxw = Yx'Yw + S~'T (the fixed inputs' columns are 0), then Lxv = Mxw Lv^-T.
    // With an upper triangular A, Yx = U A is upper triangular too.
    Eigen::Matrix<double, kStates, kInputs> Mxw;
    if (A.upper) {
      upper_t_times(Yx, Yw, nz, Mxw, StateIndices{});
    } else {
      for (int j = 0; j < nz; ++j) {
        for (int i = 0; i < kStates; ++i) Mxw(i, j) = Yx.col(i).dot(Yw.col(j));
      }
    }
    for (int j = nz; j < kInputs; ++j) Mxw.col(j).setZero();
    if (cross) {
      for (int j = 0; j < nz; ++j) {
        for (int i = 0; i < kStates; ++i) Mxw(i, j) += eq ? S.St.col(i).dot(S.T.col(j)) : S.St(j, i);
      }
    }
    S.Lxv.noalias() = Mxw.lazyProduct(S.Lvi.transpose());
    // The Schur complement P_k = Q~ + Yx'Yx - Lxv Lxv' (upper triangle), then P_k = U_k'U_k.
    StateMatrix& Mxx = S.Qt;  // Q~ is not read again: the Schur complement is formed in place
    lower_rank_update(S.Lxv, nz, Mxx, StateIndices{});
    if (A.upper) {
      upper_gram(Yx, Mxx, StateIndices{});
    } else {
      for (int j = 0; j < kStates; ++j) {
        for (int i = j; i < kStates; ++i) Mxx(i, j) += Yx.col(i).dot(Yx.col(j));
      }
    }
    // An Inf or NaN anywhere in Mxx shows on its diagonal (a Gram or rank update puts every
    // entry's square there); the factorisation itself fails on a NaN pivot.
    if (!Mxx.diagonal().allFinite() || !psd_cholesky_upper(Mxx, S.U)) return false;
  }
  return true;
}

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
