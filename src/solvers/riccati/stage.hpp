#pragma once
// The riccati IPM's per-stage workspace, one struct per role (allocated once, sized to the
// largest horizon seen): the cached data and its structure, the primal-dual iterate, the
// residuals, the Riccati factors and the Newton directions. A StageWork holds one of each, so
// the kernels that read several roles of one stage find them in one place.
#include "solvers/riccati/bounds.hpp"

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

/// The nonzeros of a kStates x kStates matrix column by column (found once per solve): the
/// dynamics A of the MPC (a discretised double integrator chain) has 24 of 100.
struct SparseStateMatrix {
  int start[kStates + 1] = {};
  int row[kStates * kStates] = {};
  double val[kStates * kStates] = {};
  bool upper = false;  // no nonzero below the diagonal: U A is upper triangular for upper U
  /// The nonzeros of A (exact zeros are left out).
  void assign(const StateMatrix& A);
};

/// Structure of the stage's data (iteration independent, set in load_data): A's nonzeros,
/// B T, the columns of G and of D that hold a nonzero (the halfplanes touch x and y only), the
/// soft rows and the equality basis, with the data they were computed from.
struct StageCache {
  SparseStateMatrix As;
  InputMatrix BT;
  // The A, B, E the structure above (and the equality basis below) were computed from: a
  // solve whose data match (the MPC's dynamics and yaw equality never change) reuses them.
  bool structure_valid = false, structure_eq_ok = true;
  StateMatrix A_seen;
  InputMatrix B_seen;
  ocp::EqualityMatrix E_seen;
  // Q and R diagonal (the MPC's weights are): their products take the diagonal only.
  bool q_diag = false, r_diag = false, weights_valid = false;
  StateMatrix Q_seen;
  InputSquare R_seen;
  int g_cols[kStates] = {}, d_cols[kInputs] = {};
  int n_g_cols = 0, n_d_cols = 0;
  // Those columns, contiguous (G and D are row-major): Gc.col(a) = G.col(g_cols[a]).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, ocp::kMaxGeneral, kStates> Gc;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, ocp::kMaxGeneral, kInputs> Dc;
  ocp::GeneralVector soft_mask;             // 1 for a soft row, 0 for a hard one
  InputSquare T = InputSquare::Identity();  // [Zb Yb]: null(E) then range(E')
  int nz = kInputs;                         // columns of Zb (free inputs)
  InputEqMatrix Yb;    // orthonormal basis of range(E'), E' = Yb R
  NullMatrix Zb;       // orthonormal basis of null(E)
  EqSquare Rinv, RinvT;
  // The same maps zero-padded to fixed size: du_p = Pe e_res (columns >= ne zero) and
  // nu = Nu g (rows >= ne zero), Pe = -Yb R^-T, Nu = -R^-1 Yb'.
  InputSquare Pe = InputSquare::Zero(), Nu = InputSquare::Zero();
};

/// The primal-dual iterate of one stage.
struct StageIterate {
  StateVector x, pi;  // pi: multiplier of x_{k+1} = A x_k + B u_k + b_k
  InputVector u;
  ocp::EqualityVector nu;
  BoundBlock<kStates> xl, xu;  // sgn -1 (lower), +1 (upper)
  BoundBlock<kInputs> ul, uu;
  // General rows G x + D u - s - g + t = 0; soft rows also have s >= 0 with multiplier lam_s.
  ocp::GeneralVector t, lam, s, lam_s;
};

/// The residuals of the current iterate (compute_residuals).
struct StageResiduals {
  ocp::GeneralVector r_g, r_w;   // row residual, slack stationarity w - lam - lam_s (soft)
  StateVector r_dyn;             // A x + B u + b - x_{k+1}
  ocp::EqualityVector r_eq;      // E u - e
  StateVector grad_x;            // Lagrangian gradient without the pi and nu terms
  InputVector grad_u;
};

/// The condensed barrier terms and the square-root Riccati factors (factorize).
struct StageFactors {
  ocp::GeneralVector d_eff;  // condensed weight of each general row
  // Square-root Riccati factors of the stage Hessian over (w, x), w = T' u: its Cholesky factor
  // is [Lv 0; Lxv U'] with P_k = U'U, U upper triangular (for k = N: of the terminal Hessian).
  InputSquare Lv, Lvi;  // Lvi = Lv^-1: the vector passes multiply, no division chains
  Eigen::Matrix<double, kStates, kInputs> Lxv;
  StateMatrix U;
  InputSquare Ht;                  // R~: R + input barriers + D' d D
  InputSquare Mww0;                // T'R~T with the fixed inputs' unit pivots (lower triangle)
  StateMatrix Qt;                  // Q~: Q + state barriers + G' d G (lower triangle)
  CrossMatrix St;                  // S~: D' d G
  // diag(d_eff) Dc (only when D has a nonzero column)
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, ocp::kMaxGeneral, kInputs> DD;
  bool cross = false;  // D has a nonzero column: S~ = D' d G is not zero
};

/// The Newton step: its right-hand side, the Riccati vector pass, the refinement's sum and the
/// directions, those of the general rows recovered from the primal ones.
struct StageDirections {
  ocp::GeneralVector beta_eff, beta_g, beta_s, corr, corr_s;  // corr: Mehrotra dt_aff dlam_aff
  ocp::GeneralVector dt, dlam, ds, dlam_s;
  StateVector p;                   // linear term of the cost-to-go
  InputVector lw, du_p;            // Lv^-1 g_w; the inputs fixed by the equality
  // Right-hand side of the condensed system (q_hat, r_hat, dynamics, equality residuals).
  StateVector rhs_x, rhs_dyn;
  InputVector rhs_u;
  ocp::EqualityVector rhs_eq;
  // Refinement: the accumulated direction.
  StateVector acc_dx, acc_pi;
  InputVector acc_du;
  ocp::EqualityVector acc_nu;
  StateVector dx, pi_lin;
  InputVector du;
  ocp::EqualityVector nu_lin;
};

/// Everything of one stage (allocated once).
struct StageWork : StageIterate, StageResiduals, StageFactors, StageCache, StageDirections {};

/// Terminal ellipsoid h(x_N) = (x_N - c)'P(x_N - c) - level, as h + t = 0, t >= 0.
struct TerminalWork {
  bool active = false;
  double t = 1.0, lam = 0.0, r = 0.0, beta = 0.0, dt = 0.0, dlam = 0.0, corr = 0.0;
  StateVector grad = StateVector::Zero();  // 2 P (x_N - c)
};

/// out = G x + D u (u may be null: no input terms) over the nonzero columns of G and D (their
/// contiguous copies Gc, Dc).
inline void rows_mul(const Stage& st, const StageCache& S, const StateVector& x,
                     const InputVector* u, ocp::GeneralVector& out) {
  out.setZero(st.num_general());
  for (int a = 0; a < S.n_g_cols; ++a) out += x(S.g_cols[a]) * S.Gc.col(a);
  if (u == nullptr) return;
  for (int a = 0; a < S.n_d_cols; ++a) out += (*u)(S.d_cols[a]) * S.Dc.col(a);
}

/// gx += G'v and (gu non-null) gu += D'v over the nonzero columns of G and D.
inline void rows_tmul_add(const StageCache& S, const ocp::GeneralVector& v, StateVector& gx,
                          InputVector* gu) {
  for (int a = 0; a < S.n_g_cols; ++a) gx(S.g_cols[a]) += S.Gc.col(a).dot(v);
  if (gu == nullptr) return;
  for (int a = 0; a < S.n_d_cols; ++a) (*gu)(S.d_cols[a]) += S.Dc.col(a).dot(v);
}

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
