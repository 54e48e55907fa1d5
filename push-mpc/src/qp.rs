//! A sparse QP with a fixed pattern on one kept clarabel solver, updated in place.

use crate::Error;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// The positions of a sparse matrix's entries, fixed once; values are written per solve.
#[derive(Debug, Clone)]
pub(crate) struct Pattern {
    rows: usize,
    cols: usize,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    /// For each entry in insertion order, its index in the CSC value array.
    slot: Vec<usize>,
}

impl Pattern {
    /// Positions `(row, col)`, unique; insertion order is the order values are given in.
    pub(crate) fn new(rows: usize, cols: usize, entries: &[(usize, usize)]) -> Self {
        let mut order: Vec<usize> = (0..entries.len()).collect();
        order.sort_by_key(|&i| (entries[i].1, entries[i].0));
        let mut colptr = vec![0; cols + 1];
        let mut rowval = Vec::with_capacity(entries.len());
        let mut slot = vec![0; entries.len()];
        for (k, &i) in order.iter().enumerate() {
            let (r, c) = entries[i];
            colptr[c + 1] += 1;
            rowval.push(r);
            slot[i] = k;
        }
        for c in 0..cols {
            colptr[c + 1] += colptr[c];
        }
        Pattern {
            rows,
            cols,
            colptr,
            rowval,
            slot,
        }
    }

    pub(crate) fn nnz(&self) -> usize {
        self.rowval.len()
    }

    /// Scatters values given in insertion order into CSC order.
    pub(crate) fn scatter(&self, values: &[f64], out: &mut [f64]) {
        for (i, &v) in values.iter().enumerate() {
            out[self.slot[i]] = v;
        }
    }

    pub(crate) fn matrix(&self, csc_values: Vec<f64>) -> CscMatrix<f64> {
        CscMatrix::new(
            self.rows,
            self.cols,
            self.colptr.clone(),
            self.rowval.clone(),
            csc_values,
        )
    }
}

/// Solver limits.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Limits {
    pub max_iter: u32,
    /// Wall-clock seconds; `None`: no deadline (results independent of machine load).
    pub deadline: Option<f64>,
}

/// `min ½ zᵀPz + qᵀz  s.t.  A z + s = b, s ∈ {0}^eq × R₊^ineq`, kept between solves.
pub(crate) struct Qp {
    solver: DefaultSolver<f64>,
    p_pattern: Pattern,
    a_pattern: Pattern,
    a_csc: Vec<f64>,
    p_csc: Vec<f64>,
}

/// The result of one QP solve.
pub(crate) struct QpResult<'a> {
    pub x: &'a [f64],
    pub status: SolverStatus,
    pub iterations: u32,
    pub objective: f64,
}

impl Qp {
    /// Builds the solver. `p_values` are for the upper triangle of P.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        p_pattern: Pattern,
        p_values: &[f64],
        q: &[f64],
        a_pattern: Pattern,
        a_values: &[f64],
        b: &[f64],
        equalities: usize,
        limits: Limits,
    ) -> Result<Self, Error> {
        let mut p_csc = vec![0.0; p_pattern.nnz()];
        p_pattern.scatter(p_values, &mut p_csc);
        let mut a_csc = vec![0.0; a_pattern.nnz()];
        a_pattern.scatter(a_values, &mut a_csc);
        let p = p_pattern.matrix(p_csc.clone());
        let a = a_pattern.matrix(a_csc.clone());
        let mut cones = Vec::new();
        if equalities > 0 {
            cones.push(SupportedConeT::ZeroConeT(equalities));
        }
        if b.len() > equalities {
            cones.push(SupportedConeT::NonnegativeConeT(b.len() - equalities));
        }
        let settings = DefaultSettings {
            verbose: false,
            presolve_enable: false,
            input_sparse_dropzeros: false,
            max_iter: limits.max_iter,
            time_limit: limits.deadline.unwrap_or(f64::INFINITY),
            // A control step needs far less than clarabel's 1e-8 defaults (1e-5: one
            // iteration fewer, no change in the closed-loop tests).
            tol_gap_abs: 1e-5,
            tol_gap_rel: 1e-5,
            tol_feas: 1e-5,
            tol_ktratio: 1e-4,
            // Refinement roughly doubled the solve time for no change the closed loop shows.
            iterative_refinement_enable: false,
            ..DefaultSettings::default()
        };
        let solver = DefaultSolver::new(&p, q, &a, b, &cones, settings)
            .map_err(|e| Error::Setup(e.to_string()))?;
        Ok(Qp {
            solver,
            p_pattern,
            a_pattern,
            a_csc,
            p_csc,
        })
    }

    /// Overwrites A's values (insertion order), q and b, then solves.
    // clarabel's update_q/update_b take `&Data` with a sized `Data`: a `Vec`, not a slice.
    #[allow(clippy::ptr_arg)]
    pub(crate) fn solve(
        &mut self,
        a_values: &[f64],
        q: &Vec<f64>,
        b: &Vec<f64>,
    ) -> Result<QpResult<'_>, Error> {
        self.a_pattern.scatter(a_values, &mut self.a_csc);
        let setup = |e: clarabel::solver::DataUpdateError| Error::Setup(e.to_string());
        self.solver.update_A(&self.a_csc).map_err(setup)?;
        self.solver.update_q(q).map_err(setup)?;
        self.solver.update_b(b).map_err(setup)?;
        self.solver.solve();
        let s = &self.solver.solution;
        Ok(QpResult {
            x: &s.x,
            status: s.status,
            iterations: s.iterations,
            objective: s.obj_val,
        })
    }

    /// The largest violation of `A z + s = b, s ∈ K` at `z` with the current data: equality
    /// rows by |b − Az|, inequality rows by how far `Az` exceeds `b`.
    pub(crate) fn violation(&self, z: &[f64], b: &[f64], equalities: usize) -> f64 {
        let p = &self.a_pattern;
        let mut az = vec![0.0; p.rows];
        for (col, &zc) in z.iter().enumerate().take(p.cols) {
            for k in p.colptr[col]..p.colptr[col + 1] {
                az[p.rowval[k]] += self.a_csc[k] * zc;
            }
        }
        az.iter()
            .zip(b)
            .enumerate()
            .map(|(row, (&a, &bi))| {
                if row < equalities {
                    (bi - a).abs()
                } else {
                    (a - bi).max(0.0)
                }
            })
            .fold(0.0, f64::max)
    }

    /// Overwrites P's values (insertion order).
    pub(crate) fn update_p(&mut self, p_values: &[f64]) -> Result<(), Error> {
        self.p_pattern.scatter(p_values, &mut self.p_csc);
        self.solver
            .update_P(&self.p_csc)
            .map_err(|e| Error::Setup(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// An equality-constrained QP against a dense KKT solve.
    #[test]
    fn equality_qp_matches_dense_kkt() {
        // min ½ zᵀ P z + qᵀ z  s.t.  E z = f, with P diagonal positive, E 2×4.
        let pd = [2.0, 1.0, 4.0, 3.0];
        let q = [1.0, -2.0, 0.5, 0.0];
        let e = [[1.0, 1.0, 0.0, 2.0], [0.0, 1.0, -1.0, 1.0]];
        let f = [1.0, -0.5];
        let p_pattern = Pattern::new(4, 4, &[(0, 0), (1, 1), (2, 2), (3, 3)]);
        let mut entries = vec![];
        let mut values = vec![];
        for (r, row) in e.iter().enumerate() {
            for (c, &v) in row.iter().enumerate() {
                if v != 0.0 {
                    entries.push((r, c));
                    values.push(v);
                }
            }
        }
        let a_pattern = Pattern::new(2, 4, &entries);
        let limits = Limits {
            max_iter: 50,
            deadline: None,
        };
        let mut qp = Qp::new(p_pattern, &pd, &q, a_pattern, &values, &f, 2, limits).unwrap();
        let (q, f) = (q.to_vec(), f.to_vec());
        let r = qp.solve(&values, &q, &f).unwrap();
        assert!(matches!(r.status, SolverStatus::Solved));
        let x = r.x.to_vec();
        // Dense KKT: [P Eᵀ; E 0] [z; y] = [−q; f].
        let mut k = DMatrix::zeros(6, 6);
        let mut rhs = DVector::zeros(6);
        for i in 0..4 {
            k[(i, i)] = pd[i];
            rhs[i] = -q[i];
        }
        for (r, row) in e.iter().enumerate() {
            for (c, &v) in row.iter().enumerate() {
                k[(4 + r, c)] = v;
                k[(c, 4 + r)] = v;
            }
            rhs[4 + r] = f[r];
        }
        let z = k.clone().lu().solve(&rhs).unwrap();
        for i in 0..4 {
            assert!((x[i] - z[i]).abs() < 1e-6, "{x:?} vs {z}");
        }
        // Updating the data in place gives the new problem's solution.
        let f2 = vec![0.0, 2.0];
        let r2 = qp.solve(&values, &q, &f2).unwrap();
        let x2 = r2.x.to_vec();
        rhs[4] = f2[0];
        rhs[5] = f2[1];
        let z2 = k.lu().solve(&rhs).unwrap();
        for i in 0..4 {
            assert!((x2[i] - z2[i]).abs() < 1e-6);
        }
    }
}
