//! The contact problem of the seed's eq. (1) (MODEL.md §5): g_i = δ*_i + Σ_j C_ij·F_j +
//! u_loc,i(F_i), g ≥ 0, F ≥ 0, F·g = 0, solved by an active-set Newton method (choice),
//! warm-started from the previous set and forces. Stack storage only.
//!
//! At the solution the active equations g_A(F_A, δ*_A) = 0 give, by implicit
//! differentiation, dF_A/dδ*_A = −(C_AA + diag(u′_loc))⁻¹: the tangent of the solve itself.

// Index loops over the small dense matrices mirror the elimination formulas.
#![allow(clippy::needless_range_loop)]

use super::candidates::MAX_CANDIDATES;

const N: usize = MAX_CANDIDATES;

/// Why the solve failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolveError {
    /// The active set or the Newton iteration did not settle within the iteration limit.
    NotConverged { residual: f64 },
    /// The active equations are singular (a zero or negative compliance).
    Singular,
}

impl std::fmt::Display for SolveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolveError::NotConverged { residual } => {
                write!(f, "the contact solve did not converge (gap residual {residual:e} m)")
            }
            SolveError::Singular => write!(f, "the contact compliance matrix is singular"),
        }
    }
}

impl std::error::Error for SolveError {}

/// One contact problem of `count` pairs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactProblem<L: Fn(usize, f64) -> (f64, f64)> {
    pub count: usize,
    /// δ*_i, m.
    pub separation: [f64; N],
    /// Global compliance C_ij (both gears), m/N.
    pub compliance: [[f64; N]; N],
    /// (u_loc(F), du_loc/dF) of pair i at force F.
    pub local: L,
}

/// The solution: forces, gaps, and the sensitivity of the forces on the active set.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactSolution {
    pub count: usize,
    pub force: [f64; N],
    pub gap: [f64; N],
    pub active: [bool; N],
    /// −dF_i/dδ*_j (zero off the active set), N/m: (C_AA + diag u′)⁻¹ scattered.
    pub stiffness: [[f64; N]; N],
    pub iterations: usize,
}

/// Gaussian elimination with partial pivoting of the leading `n`×`n` block; `rhs` holds
/// `columns` right-hand sides, overwritten with the solution.
fn solve_dense(
    a: &mut [[f64; N]; N],
    n: usize,
    rhs: &mut [[f64; N]; N],
    columns: usize,
) -> Result<(), SolveError> {
    // One and two pairs, the usual cases: closed forms (Cramer's rule).
    if n == 1 {
        if a[0][0] == 0.0 || !a[0][0].is_finite() {
            return Err(SolveError::Singular);
        }
        for c in 0..columns {
            rhs[0][c] /= a[0][0];
        }
        return Ok(());
    }
    if n == 2 {
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        if det == 0.0 || !det.is_finite() {
            return Err(SolveError::Singular);
        }
        for c in 0..columns {
            let (b0, b1) = (rhs[0][c], rhs[1][c]);
            rhs[0][c] = (a[1][1] * b0 - a[0][1] * b1) / det;
            rhs[1][c] = (a[0][0] * b1 - a[1][0] * b0) / det;
        }
        return Ok(());
    }
    for k in 0..n {
        let mut pivot = k;
        for i in k + 1..n {
            if a[i][k].abs() > a[pivot][k].abs() {
                pivot = i;
            }
        }
        if a[pivot][k] == 0.0 || !a[pivot][k].is_finite() {
            return Err(SolveError::Singular);
        }
        a.swap(k, pivot);
        rhs.swap(k, pivot);
        for i in k + 1..n {
            let factor = a[i][k] / a[k][k];
            for j in k..n {
                a[i][j] -= factor * a[k][j];
            }
            for c in 0..columns {
                rhs[i][c] -= factor * rhs[k][c];
            }
        }
    }
    for k in (0..n).rev() {
        for c in 0..columns {
            let mut sum = rhs[k][c];
            for j in k + 1..n {
                sum -= a[k][j] * rhs[j][c];
            }
            rhs[k][c] = sum / a[k][k];
        }
    }
    Ok(())
}

/// Gap tolerance of the solve, m (far below any deflection of interest, 1e-6 of a µm).
pub const GAP_TOLERANCE: f64 = 1e-12;
const MAX_ITERATIONS: usize = 60;

impl<L: Fn(usize, f64) -> (f64, f64)> ContactProblem<L> {
    fn gaps(&self, force: &[f64; N], gap: &mut [f64; N], slope: &mut [f64; N]) {
        for i in 0..self.count {
            let mut g = self.separation[i];
            for j in 0..self.count {
                g += self.compliance[i][j] * force[j];
            }
            // u_loc(0) = 0, and the slope of an unloaded pair is looked up once it is loaded.
            let (u, du) = if force[i] > 0.0 { (self.local)(i, force[i]) } else { (0.0, 0.0) };
            gap[i] = g + u;
            slope[i] = du;
        }
    }

    /// Solves from the warm start `warm` (its forces and active set, same pair order).
    pub fn solve(&self, warm: Option<&ContactSolution>) -> Result<ContactSolution, SolveError> {
        let mut solution = warm.copied().unwrap_or_default();
        self.solve_in_place(&mut solution, warm.is_some())?;
        Ok(solution)
    }

    /// [`Self::solve`] into `solution`, warm-started from it when `warm` (no copies of the
    /// result; `solution` is left as it was when the solve fails).
    pub fn solve_in_place(&self, solution: &mut ContactSolution, warm: bool) -> Result<(), SolveError> {
        let n = self.count;
        let mut force = [0.0; N];
        let mut active = [false; N];
        let warm = if warm { Some(&*solution) } else { None };
        for i in 0..n {
            let previous = warm.filter(|w| w.count == n && w.active[i]).map(|w| w.force[i]);
            if let Some(f) = previous {
                active[i] = true;
                force[i] = f;
            } else if self.separation[i] < 0.0 {
                active[i] = true;
            }
            if active[i] && force[i] <= 0.0 {
                // Alone on its own compliance: F = −δ*/C_ii (positive for an overlap).
                force[i] = (-self.separation[i] / self.compliance[i][i]).max(1.0);
            }
        }
        let mut gap = [0.0; N];
        let mut slope = [0.0; N];
        let mut index = [0usize; N];
        for iteration in 0..MAX_ITERATIONS {
            self.gaps(&force, &mut gap, &mut slope);
            // Converged: active gaps closed, inactive gaps open, forces non-negative.
            let mut residual: f64 = 0.0;
            let mut worst_open = (GAP_TOLERANCE, n);
            for i in 0..n {
                if active[i] {
                    residual = residual.max(gap[i].abs());
                } else if -gap[i] > worst_open.0 {
                    worst_open = (-gap[i], i);
                }
            }
            if residual <= GAP_TOLERANCE && worst_open.1 == n {
                return self.finish(force, gap, slope, active, iteration, solution);
            }
            if residual <= 1e3 * GAP_TOLERANCE && worst_open.1 < n {
                // Add the most penetrating inactive pair.
                let i = worst_open.1;
                active[i] = true;
                force[i] = (-gap[i] / self.compliance[i][i]).max(1.0);
                continue;
            }
            // Newton step on the active equations.
            let mut m = 0;
            for i in 0..n {
                if active[i] {
                    index[m] = i;
                    m += 1;
                }
            }
            if m == 0 {
                // Nothing active and something penetrates (handled above) or all open.
                let i = worst_open.1;
                if i == n {
                    return self.finish(force, gap, slope, active, iteration, solution);
                }
                active[i] = true;
                force[i] = (-gap[i] / self.compliance[i][i]).max(1.0);
                continue;
            }
            let mut jacobian = [[0.0; N]; N];
            let mut rhs = [[0.0; N]; N];
            for a in 0..m {
                for b in 0..m {
                    jacobian[a][b] = self.compliance[index[a]][index[b]];
                }
                jacobian[a][a] += slope[index[a]];
                rhs[a][0] = -gap[index[a]];
            }
            solve_dense(&mut jacobian, m, &mut rhs, 1)?;
            // The longest step that keeps every force ≥ 0; the one that hits zero leaves.
            let mut step = 1.0;
            let mut leaving = n;
            for a in 0..m {
                let (i, d) = (index[a], rhs[a][0]);
                if force[i] + d < 0.0 {
                    let t = force[i] / -d;
                    if t < step {
                        step = t;
                        leaving = i;
                    }
                }
            }
            for a in 0..m {
                force[index[a]] += step * rhs[a][0];
            }
            if leaving < n {
                force[leaving] = 0.0;
                active[leaving] = false;
            }
        }
        self.gaps(&force, &mut gap, &mut slope);
        let residual = (0..n).filter(|&i| active[i]).map(|i| gap[i].abs()).fold(0.0, f64::max);
        Err(SolveError::NotConverged { residual })
    }

    fn finish(
        &self,
        force: [f64; N],
        gap: [f64; N],
        slope: [f64; N],
        active: [bool; N],
        iterations: usize,
        out: &mut ContactSolution,
    ) -> Result<(), SolveError> {
        let n = self.count;
        let mut index = [0usize; N];
        let mut m = 0;
        for i in 0..n {
            if active[i] {
                index[m] = i;
                m += 1;
            }
        }
        let mut inverse = [[0.0; N]; N];
        if m > 0 {
            let mut jacobian = [[0.0; N]; N];
            for a in 0..m {
                for b in 0..m {
                    jacobian[a][b] = self.compliance[index[a]][index[b]];
                }
                jacobian[a][a] += slope[index[a]];
                inverse[a][a] = 1.0;
            }
            solve_dense(&mut jacobian, m, &mut inverse, m)?;
        }
        // Only now, the solve having succeeded, is the result written.
        out.stiffness = [[0.0; N]; N];
        for a in 0..m {
            for b in 0..m {
                out.stiffness[index[a]][index[b]] = inverse[a][b];
            }
        }
        (out.count, out.force, out.gap, out.active, out.iterations) = (n, force, gap, active, iterations);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Local = fn(usize, f64) -> (f64, f64);

    fn no_local(_: usize, _: f64) -> (f64, f64) {
        (0.0, 0.0)
    }

    fn linear(count: usize, separation: &[f64], compliance: &[&[f64]]) -> ContactProblem<Local> {
        let mut problem = ContactProblem {
            count,
            separation: [0.0; N],
            compliance: [[0.0; N]; N],
            local: no_local as Local,
        };
        for i in 0..count {
            problem.separation[i] = separation[i];
            for j in 0..count {
                problem.compliance[i][j] = compliance[i][j];
            }
        }
        problem
    }

    /// Two coupled springs: with both active the 2×2 system has a closed-form solution.
    #[test]
    fn two_coupled_pairs_match_the_linear_solution() {
        let (c11, c12, c22) = (2e-8, 0.5e-8, 3e-8);
        let delta = [-20e-6, -10e-6];
        let problem = linear(2, &delta, &[&[c11, c12], &[c12, c22]]);
        let s = problem.solve(None).unwrap();
        let det = c11 * c22 - c12 * c12;
        let f1 = (-delta[0] * c22 + delta[1] * c12) / det;
        let f2 = (-delta[1] * c11 + delta[0] * c12) / det;
        assert!((s.force[0] - f1).abs() < 1e-6 * f1 && (s.force[1] - f2).abs() < 1e-6 * f2, "{s:?}");
        // Stiffness = inverse of C.
        assert!((s.stiffness[0][0] - c22 / det).abs() < 1e-9 * c22 / det);
    }

    /// A pair pulled apart by its neighbour's load leaves the active set (F = 0, g > 0).
    #[test]
    fn a_lifted_pair_carries_no_force() {
        // Pair 1 barely overlaps; the load on pair 0 opens it through a negative coupling…
        // here a positive coupling: pair 0's force pushes pair 1's surface away.
        let problem = linear(2, &[-20e-6, -1e-6], &[&[2e-8, 1e-8], &[1e-8, 2e-8]]);
        let s = problem.solve(None).unwrap();
        // Pair 0 alone: F0 = 1000 N, gap 1 = −1e-6 + 1e-8·1000 = 9e-6 > 0.
        assert!((s.force[0] - 1000.0).abs() < 1e-6 && s.force[1] == 0.0 && !s.active[1], "{s:?}");
        assert!((s.gap[1] - 9e-6).abs() < 1e-12);
    }

    /// Three coupled pairs (the elimination path): the active equations hold and the
    /// stiffness is the inverse of the compliance.
    #[test]
    fn three_coupled_pairs_satisfy_their_equations() {
        let rows = [[3e-8, 1e-8, 0.2e-8], [1e-8, 2e-8, 0.5e-8], [0.2e-8, 0.5e-8, 4e-8]];
        let delta = [-30e-6, -25e-6, -20e-6];
        let problem = linear(3, &delta, &[&rows[0], &rows[1], &rows[2]]);
        let s = problem.solve(None).unwrap();
        for i in 0..3 {
            let g: f64 = delta[i] + (0..3).map(|j| rows[i][j] * s.force[j]).sum::<f64>();
            assert!(s.active[i] && s.force[i] > 0.0 && g.abs() < 1e-15, "{s:?}");
            for j in 0..3 {
                let product: f64 = (0..3).map(|k| s.stiffness[i][k] * rows[k][j]).sum();
                assert!((product - if i == j { 1.0 } else { 0.0 }).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn open_gaps_carry_nothing() {
        let rows = [[1e-8, 0.0, 0.0], [0.0, 1e-8, 0.0], [0.0, 0.0, 1e-8]];
        let problem = linear(3, &[1e-6, 2e-6, 5e-5], &[&rows[0], &rows[1], &rows[2]]);
        let s = problem.solve(None).unwrap();
        assert!(s.force.iter().all(|&f| f == 0.0));
    }
}
