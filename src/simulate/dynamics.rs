//! The leg as `N` clamped-free modes and the tip coordinate (docs/src/model.md, "Beyond one mode"),
//! and the exact solution of each stick or slip phase: between events the equations are
//! linear with piecewise-linear forcing, so the augmented state
//! `w = (psi, psi_dot, p, p_dot, 1, tau)` obeys `w' = A w` and `w(t + h) = exp(A h) w(t)`.

use nalgebra::{DMatrix, DVector};

use crate::model::modes::{CantileverMode, integrate};
use crate::model::{Design, GRAVITY, LegModel};
use crate::problem::DampingModel;

/// Whether the tip sticks or slips, and the friction force while it slips.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Phase {
    /// `p_dot = 0`; the friction force is whatever holds the tip.
    Stick,
    /// The tip slides; the friction force is this constant (`-mu_k m g sign(p_dot)`).
    Slip(f64),
}

/// The matrices of the equations of motion of one design.
#[derive(Debug, Clone)]
pub struct LegDynamics {
    /// Number of modes.
    pub modes: usize,
    /// Total mass `m`, kg.
    pub mass: f64,
    /// `D_n`, kg.
    pub coupling: DVector<f64>,
    /// `M_nk`, kg.
    pub modal_mass: DMatrix<f64>,
    /// `K_n`, N/m.
    pub stiffness: DVector<f64>,
    /// The damping matrix on the modal coordinates: `C_n = 2 xi sqrt(K_n M_nn)` on the
    /// diagonal (modal), or `alpha M + beta K` (Rayleigh), N s/m.
    pub damping: DMatrix<f64>,
    /// `phi_n(L)`.
    pub tip: DVector<f64>,
    /// The piezo forcing per unit of the normalised sawtooth: `-phi_n'(L) M_p(V0)`, N, with
    /// the polarity that drives the body forward (`|d31|`, as the formula).
    pub forcing: DVector<f64>,
    /// Drive period `T`, s.
    pub period: f64,
    /// `m g`, N.
    pub weight: f64,
}

impl LegDynamics {
    /// The dynamics of `design` with `modes` modes and modal damping ratio `xi`.
    pub fn new(model: &LegModel, design: &Design<f64>, modes: usize, xi: f64) -> Self {
        Self::with_damping(model, design, modes, DampingModel::Modal, xi)
    }

    /// The dynamics with the damping of `damping` (`xi` is the modal model's ratio).
    pub fn with_damping(
        model: &LegModel,
        design: &Design<f64>,
        modes: usize,
        damping: DampingModel,
        xi: f64,
    ) -> Self {
        let perf = model.evaluate(design, 1.0);
        let length = design.leg_length;
        let m_b = design.body_mass;
        let rho_a_l = perf.leg_mass; // (rhoA)_eq * L of all legs
        let shapes: Vec<CantileverMode> = (1..=modes).map(CantileverMode::new).collect();
        let tip = DVector::from_iterator(modes, shapes.iter().map(|s| s.tip()));
        let coupling = DVector::from_iterator(
            modes,
            shapes
                .iter()
                .map(|s| m_b * s.tip() + rho_a_l * integrate(|x| s.tip() - s.shape(x))),
        );
        let modal_mass = DMatrix::from_fn(modes, modes, |n, k| {
            let (a, b) = (&shapes[n], &shapes[k]);
            m_b * a.tip() * b.tip()
                + rho_a_l * integrate(|x| (a.shape(x) - a.tip()) * (b.shape(x) - b.tip()))
        });
        let stiffness = DVector::from_iterator(
            modes,
            shapes
                .iter()
                .map(|s| perf.bending_stiffness * s.beta.powi(4) / length.powi(3)),
        );
        let damping = match damping.rayleigh_coefficients() {
            Some((alpha, beta)) => &modal_mass * alpha + DMatrix::from_diagonal(&stiffness) * beta,
            None => DMatrix::from_fn(modes, modes, |n, k| {
                if n == k {
                    2.0 * xi * (stiffness[n] * modal_mass[(n, n)]).sqrt()
                } else {
                    0.0
                }
            }),
        };
        // M_p(V0) = |e31| V0 b (h_p/2 - z_n); Q = 2 phi_1'(L) M_p for the first mode.
        let moment = perf.piezo_force * length / (2.0 * shapes[0].tip_slope());
        let forcing = DVector::from_iterator(
            modes,
            shapes.iter().map(|s| -s.tip_slope() / length * moment),
        );
        LegDynamics {
            modes,
            mass: perf.total_mass,
            coupling,
            modal_mass,
            stiffness,
            damping,
            tip,
            forcing,
            period: 1.0 / design.frequency,
            weight: perf.total_mass * GRAVITY,
        }
    }

    /// Size of the augmented state.
    pub fn size(&self) -> usize {
        2 * self.modes + 4
    }

    /// The effective mass matrix of the modal equations in a phase: `M` in stick,
    /// `M - D D'/m` in slip (the tip's own inertia eliminated).
    pub fn effective_mass(&self, phase: Phase) -> DMatrix<f64> {
        match phase {
            Phase::Stick => self.modal_mass.clone(),
            Phase::Slip(_) => {
                &self.modal_mass - &self.coupling * self.coupling.transpose() / self.mass
            }
        }
    }

    /// The modes of a phase's modal equations (undamped), each as its frequency (Hz) and
    /// damping ratio `v' C v / (2 w)` (`v` mass-normalised; the off-diagonal coupling that
    /// `C` may add between these modes is left out), by increasing frequency.
    pub fn phase_modes(&self, phase: Phase) -> Vec<(f64, f64)> {
        let Some(chol) = self.effective_mass(phase).cholesky() else {
            return Vec::new();
        };
        let Some(linv) = chol.l().try_inverse() else {
            return Vec::new();
        };
        let sym = &linv * DMatrix::from_diagonal(&self.stiffness) * linv.transpose();
        let c = &linv * &self.damping * linv.transpose();
        let eig = sym.symmetric_eigen();
        let mut out: Vec<(f64, f64)> = (0..self.modes)
            .map(|j| {
                let w = eig.eigenvalues[j].max(0.0).sqrt();
                let v = eig.eigenvectors.column(j);
                let cj = (v.transpose() * &c * v)[0];
                (w / (2.0 * std::f64::consts::PI), cj / (2.0 * w))
            })
            .collect();
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        out
    }

    /// The largest angular frequency of a phase's modal equations, rad/s.
    pub fn highest_frequency(&self, phase: Phase) -> f64 {
        let me = self.effective_mass(phase);
        let Some(chol) = me.cholesky() else {
            return f64::INFINITY;
        };
        let linv = chol
            .l()
            .try_inverse()
            .unwrap_or_else(|| DMatrix::zeros(self.modes, self.modes));
        let k = DMatrix::from_diagonal(&self.stiffness);
        let sym = &linv * k * linv.transpose();
        sym.symmetric_eigenvalues().max().max(0.0).sqrt()
    }

    /// The lowest natural frequency of the stuck leg, Hz (the stick-phase fundamental).
    pub fn stick_fundamental(&self) -> f64 {
        let me = self.effective_mass(Phase::Stick);
        let Some(chol) = me.cholesky() else {
            return f64::NAN;
        };
        let linv = chol
            .l()
            .try_inverse()
            .unwrap_or_else(|| DMatrix::zeros(self.modes, self.modes));
        let sym = &linv * DMatrix::from_diagonal(&self.stiffness) * linv.transpose();
        sym.symmetric_eigenvalues().min().max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
    }

    /// The rows of `psi_ddot` as a linear function of the augmented state, for a phase and
    /// the half-period's sawtooth offset `s0` (the normalised drive is `s0 + 2 tau/T`).
    fn acceleration_rows(&self, phase: Phase, s0: f64) -> DMatrix<f64> {
        let n = self.modes;
        let mut rhs = DMatrix::zeros(n, self.size());
        for i in 0..n {
            rhs[(i, i)] = -self.stiffness[i];
            for k in 0..n {
                rhs[(i, n + k)] = -self.damping[(i, k)];
            }
            let friction = match phase {
                Phase::Stick => 0.0,
                Phase::Slip(f) => self.coupling[i] * f / self.mass,
            };
            rhs[(i, 2 * n + 2)] = self.forcing[i] * s0 + friction;
            rhs[(i, 2 * n + 3)] = self.forcing[i] * 2.0 / self.period;
        }
        let me = self.effective_mass(phase);
        me.lu()
            .solve(&rhs)
            .unwrap_or_else(|| DMatrix::from_element(n, self.size(), f64::NAN))
    }

    /// `A` of `w' = A w` in a phase.
    pub fn system(&self, phase: Phase, s0: f64) -> DMatrix<f64> {
        let n = self.modes;
        let size = self.size();
        let acc = self.acceleration_rows(phase, s0);
        let mut a = DMatrix::zeros(size, size);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
        }
        a.view_mut((n, 0), (n, size)).copy_from(&acc);
        a[(2 * n, 2 * n + 1)] = 1.0;
        if let Phase::Slip(f) = phase {
            // m p_ddot = F + D' psi_ddot
            let row = (self.coupling.transpose() * &acc) / self.mass;
            a.view_mut((2 * n + 1, 0), (1, size)).copy_from(&row);
            a[(2 * n + 1, 2 * n + 2)] += f / self.mass;
        }
        a[(2 * n + 3, 2 * n + 2)] = 1.0; // tau' = 1
        a
    }

    /// The force that holds the tip in stick, `F_hold = -D' psi_ddot`, as a row on `w`.
    pub fn holding_row(&self, s0: f64) -> DVector<f64> {
        let acc = self.acceleration_rows(Phase::Stick, s0);
        -(acc.transpose() * &self.coupling)
    }
}
