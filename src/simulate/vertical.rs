//! The vertical motion of the tip, to leading order (docs/src/model.md, "Vertical motion"): an
//! inextensible leg shortens by `delta = psi' G psi / (2L)` as it bends, so in contact the
//! floor pushes with `N = m g - (psi_dot' H psi_dot + psi' H psi_ddot)/L` (V1) instead of
//! `m g`, `H = m_b G + m_leg E`. The horizontal equations stay those of [`LegDynamics`].

use nalgebra::{DMatrix, DVector};

use super::dynamics::{LegDynamics, Phase};
use super::normal::NormalForm;
use crate::model::modes::{CantileverMode, integrate};
use crate::model::{Design, GRAVITY, LegModel};

/// `G_nk = Int_0^1 Phi_n' Phi_k' dX` and `E_nk = Int_0^1 X Phi_n' Phi_k' dX` of the first
/// `modes` clamped-free modes (`|Phi_n(1)| = 2`).
pub fn foreshortening_kernels(modes: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let shapes: Vec<CantileverMode> = (1..=modes).map(CantileverMode::new).collect();
    let g = DMatrix::from_fn(modes, modes, |n, k| {
        integrate(|x| shapes[n].slope(x) * shapes[k].slope(x))
    });
    let e = DMatrix::from_fn(modes, modes, |n, k| {
        integrate(|x| x * shapes[n].slope(x) * shapes[k].slope(x))
    });
    (g, e)
}

/// `Lambda = 2 omega_c^2 delta_s / g`: the swing of the normal force at the free-tip leg
/// frequency `omega_c = sqrt(K/m_leg)`, `delta_s = G11 psi_s^2/(2L)` the static
/// foreshortening at `V0`, `psi_s = Q/(2K)` (one mode). Of order 1, the normal force can
/// reach zero after a sawtooth jump; well below 1, `N = m g` holds.
pub fn lambda(model: &LegModel, design: &Design<f64>) -> f64 {
    let perf = model.evaluate(design, 1.0);
    let g11 = foreshortening_kernels(1).0[(0, 0)];
    let k = perf.modal_stiffness;
    let psi_s = perf.piezo_force / (2.0 * k);
    let delta_s = g11 * psi_s * psi_s / (2.0 * design.leg_length);
    2.0 * (k / perf.leg_mass) * delta_s / GRAVITY
}

/// The vertical equations of one design, per half-period where the drive enters.
#[derive(Debug, Clone)]
pub struct VerticalDynamics {
    /// `H = m_b G + m_leg E`, kg.
    pub h: DMatrix<f64>,
    /// Leg length `L`, m.
    pub length: f64,
    /// Total mass `m`, kg.
    pub mass: f64,
    /// `m g`, N.
    pub weight: f64,
    /// `Lambda` of [`lambda`].
    pub lambda: f64,
    modes: usize,
    /// The stick-phase normal force, per half-period.
    stick_normal: [NormalForm; 2],
    /// `A` of stick, per half-period.
    stick: [DMatrix<f64>; 2],
    /// `A` of the phase without friction (slip at `F = 0`, flight), per half-period.
    free: [DMatrix<f64>; 2],
    /// The slip-phase normal force, per half-period.
    slip_normal: [NormalForm; 2],
    /// `dw'/dF`: how a friction force enters the slip equations.
    friction_column: DVector<f64>,
    /// `(A^-1) e_0` of `A = [[m, -D'], [-D, M]]`: `(p', psi')` per unit tip impulse.
    tip_response: DVector<f64>,
}

impl VerticalDynamics {
    /// The vertical equations of `design` beside its horizontal `dynamics`.
    pub fn new(model: &LegModel, design: &Design<f64>, dynamics: &LegDynamics) -> Self {
        let n = dynamics.modes;
        let perf = model.evaluate(design, 1.0);
        let (g, e) = foreshortening_kernels(n);
        let h = g * design.body_mass + e * perf.leg_mass;
        let rows = |phase, s0| dynamics.system(phase, s0).rows(n, n).into_owned();
        let offsets = [0.0, -1.0];
        let free = offsets.map(|s0| dynamics.system(Phase::Slip(0.0), s0));
        let friction_column = (dynamics.system(Phase::Slip(1.0), 0.0) - &free[0])
            .column(2 * n + 2)
            .into_owned();
        let mut full = DMatrix::zeros(n + 1, n + 1);
        full[(0, 0)] = dynamics.mass;
        for i in 0..n {
            full[(0, i + 1)] = -dynamics.coupling[i];
            full[(i + 1, 0)] = -dynamics.coupling[i];
            for k in 0..n {
                full[(i + 1, k + 1)] = dynamics.modal_mass[(i, k)];
            }
        }
        let mut unit = DVector::zeros(n + 1);
        unit[0] = 1.0;
        let tip_response = full
            .lu()
            .solve(&unit)
            .unwrap_or_else(|| DVector::from_element(n + 1, f64::NAN));
        let sizes = (design.leg_length, dynamics.weight);
        let c: Vec<f64> = friction_column.rows(n, n).iter().copied().collect();
        let slip_normal = free
            .each_ref()
            .map(|a| NormalForm::new(&h, &a.rows(n, n).into_owned(), Some(&c), sizes));
        let stick_normal =
            offsets.map(|s0| NormalForm::new(&h, &rows(Phase::Stick, s0), None, sizes));
        VerticalDynamics {
            h,
            length: design.leg_length,
            mass: dynamics.mass,
            weight: dynamics.weight,
            lambda: lambda(model, design),
            modes: n,
            stick_normal,
            stick: offsets.map(|s0| dynamics.system(Phase::Stick, s0)),
            free,
            slip_normal,
            friction_column,
            tip_response,
        }
    }

    fn psi<'a>(&self, w: &'a DVector<f64>) -> nalgebra::DVectorView<'a, f64> {
        w.rows(0, self.modes)
    }

    fn psi_dot<'a>(&self, w: &'a DVector<f64>) -> nalgebra::DVectorView<'a, f64> {
        w.rows(self.modes, self.modes)
    }

    /// `u' H v`.
    fn form(&self, u: nalgebra::DVectorView<f64>, v: nalgebra::DVectorView<f64>) -> f64 {
        let n = self.modes;
        let (h, u, v) = (self.h.as_slice(), u.as_slice(), v.as_slice());
        let mut sum = 0.0;
        for (column, vk) in h.chunks_exact(n).zip(v) {
            let hv: f64 = column.iter().zip(u).map(|(c, ui)| c * ui).sum();
            sum += hv * vk;
        }
        sum
    }

    /// `(psi, psi_dot)` and `tau` of an augmented state.
    fn reduced<'a>(&self, w: &'a DVector<f64>) -> (&'a [f64], f64) {
        let n = self.modes;
        (&w.as_slice()[..2 * n], w[2 * n + 3])
    }

    /// (V1): the normal force with the tip stuck, N.
    pub fn stick_normal(&self, w: &DVector<f64>, half: usize) -> f64 {
        let (x, tau) = self.reduced(w);
        self.stick_normal[half % 2].value(x, tau, 0.0)
    }

    /// The rate of the stick-phase normal force along `w' = w_dot`.
    pub fn stick_normal_rate(&self, w: &DVector<f64>, w_dot: &DVector<f64>, half: usize) -> f64 {
        let (x, tau) = self.reduced(w);
        let x_dot = &w_dot.as_slice()[..2 * self.modes];
        self.stick_normal[half % 2].rate(x, x_dot, tau, 0.0)
    }

    /// The system `w' = A w` of stick.
    pub fn stick_system(&self, half: usize) -> &DMatrix<f64> {
        &self.stick[half % 2]
    }

    /// The system `w' = A w` of the phase without friction.
    pub fn free_system(&self, half: usize) -> &DMatrix<f64> {
        &self.free[half % 2]
    }

    /// The slip-phase normal force with the friction `F = fhat N` (`fhat = +-mu_k`),
    /// solved together with the accelerations `psi_ddot = a0 + c F`:
    /// `N = [m g - (psi_dot' H psi_dot + psi' H a0)/L] / [1 + fhat psi' H c/L]`.
    /// `None` where the denominator is not positive (friction and normal force cannot be
    /// solved for: a Painleve paradox).
    pub fn slip_normal(&self, w: &DVector<f64>, half: usize, fhat: f64) -> Option<f64> {
        let (x, tau) = self.reduced(w);
        let normal = self.slip_normal_reduced(x, tau, half, fhat);
        (!normal.is_nan()).then_some(normal)
    }

    /// [`Self::slip_normal`] from the modal coordinates and rates `x = (psi, psi_dot)` and
    /// the drive's time `tau` in the half-period (NaN for `None`), without allocating.
    pub fn slip_normal_reduced(&self, x: &[f64], tau: f64, half: usize, fhat: f64) -> f64 {
        self.slip_normal[half % 2].value(x, tau, fhat)
    }

    /// The slip equations: `w' = A0 w + b fhat N(w)`, and `N` (NaN where it cannot be
    /// solved for).
    pub fn slip_rate(&self, w: &DVector<f64>, half: usize, fhat: f64) -> (DVector<f64>, f64) {
        let normal = self.slip_normal(w, half, fhat).unwrap_or(f64::NAN);
        (self.slip_rate_with(w, half, fhat * normal), normal)
    }

    /// `dw'/dF`: how a friction force enters the slip equations.
    pub fn friction_column(&self) -> &DVector<f64> {
        &self.friction_column
    }

    /// The slip equations with the friction force `u`: `w' = A0 w + b u`.
    pub fn slip_rate_with(&self, w: &DVector<f64>, half: usize, u: f64) -> DVector<f64> {
        let mut rate = &self.free[half % 2] * w;
        rate.axpy(u, &self.friction_column, 1.0);
        rate
    }

    /// The slip equations' rate, the normal force and its rate along them.
    pub fn slip_normal_rate(
        &self,
        w: &DVector<f64>,
        half: usize,
        fhat: f64,
    ) -> (DVector<f64>, f64, f64) {
        let (rate, normal) = self.slip_rate(w, half, fhat);
        let (x, tau) = self.reduced(w);
        let x_dot = &rate.as_slice()[..2 * self.modes];
        let normal_rate = self.slip_normal[half % 2].rate(x, x_dot, tau, fhat);
        (rate, normal, normal_rate)
    }

    /// How far the bending lowers the centre of mass below the tip's contact height:
    /// `psi' H psi / (2 m L)`, and its rate, m and m/s.
    pub fn lowering(&self, w: &DVector<f64>) -> (f64, f64) {
        let (psi, rate) = (self.psi(w), self.psi_dot(w));
        let scale = self.mass * self.length;
        (
            self.form(psi, psi) / (2.0 * scale),
            self.form(psi, rate) / scale,
        )
    }

    /// How far the bending lowers the centre of mass, [`Self::lowering`] without its rate, m.
    pub fn lowering_only(&self, w: &DVector<f64>) -> f64 {
        let psi = self.psi(w);
        let scale = self.mass * self.length;
        self.form(psi, psi) / (2.0 * scale)
    }

    /// `(p', psi')` per unit horizontal impulse on the tip.
    pub fn tip_response(&self) -> &DVector<f64> {
        &self.tip_response
    }
}
