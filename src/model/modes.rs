//! Clamped-free cantilever modes: the roots of `cos(b)cosh(b) = -1` and the shape integrals
//! the model needs (docs/src/model.md, "One mode"; the paper's eq. 43 constants).

use std::sync::OnceLock;

/// One clamped-free mode `Phi(X) = cosh(kX) - cos(kX) - s*(sinh(kX) - sin(kX))` on
/// `X = x/L` in `[0, 1]`, normalised so that `Int_0^1 Phi^2 = 1` and `|Phi(1)| = 2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CantileverMode {
    /// `beta_n`, the n-th root of `cos(b)cosh(b) = -1`.
    pub beta: f64,
    /// `s = (cosh k + cos k)/(sinh k + sin k)`.
    pub sigma: f64,
    /// `1 - s`, kept separately because it is tiny for high modes (cancellation).
    one_minus_sigma: f64,
}

/// The n-th root (n >= 1) of `cos(b)cosh(b) = -1`, bracketed in `((n-1)pi, n pi)` where
/// `cos(b) + 1/cosh(b)` changes sign exactly once, then bisected to machine precision.
pub fn cantilever_root(n: usize) -> f64 {
    let g = |b: f64| b.cos() + 1.0 / b.cosh();
    let pi = std::f64::consts::PI;
    let (mut lo, mut hi) = ((n as f64 - 1.0) * pi, n as f64 * pi);
    let mut g_lo = g(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let g_mid = g(mid);
        if (g_mid > 0.0) == (g_lo > 0.0) {
            lo = mid;
            g_lo = g_mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

impl CantileverMode {
    /// The n-th mode, n >= 1.
    pub fn new(n: usize) -> Self {
        let k = cantilever_root(n.max(1));
        let denom = k.sinh() + k.sin();
        let sigma = (k.cosh() + k.cos()) / denom;
        // 1 - s = (sinh k + sin k - cosh k - cos k)/(sinh k + sin k), sinh - cosh = -e^-k.
        let one_minus_sigma = (-(-k).exp() + k.sin() - k.cos()) / denom;
        CantileverMode {
            beta: k,
            sigma,
            one_minus_sigma,
        }
    }

    /// `cosh(kX) - s*sinh(kX)` and `sinh(kX) - s*cosh(kX)` without cancellation.
    fn hyperbolic_parts(&self, x: f64) -> (f64, f64) {
        let kx = self.beta * x;
        let (ep, em) = (kx.exp(), (-kx).exp());
        let (a, b) = (self.one_minus_sigma, 1.0 + self.sigma);
        (0.5 * (a * ep + b * em), 0.5 * (a * ep - b * em))
    }

    /// `Phi(X)`.
    pub fn shape(&self, x: f64) -> f64 {
        let kx = self.beta * x;
        let (ch, _) = self.hyperbolic_parts(x);
        ch - kx.cos() + self.sigma * kx.sin()
    }

    /// `dPhi/dX`.
    pub fn slope(&self, x: f64) -> f64 {
        let kx = self.beta * x;
        let (_, sh) = self.hyperbolic_parts(x);
        self.beta * (sh + kx.sin() + self.sigma * kx.cos())
    }

    /// `Phi(1)`, the tip value.
    pub fn tip(&self) -> f64 {
        self.shape(1.0)
    }

    /// `Phi'(1)`, the tip slope in `X`.
    pub fn tip_slope(&self) -> f64 {
        self.slope(1.0)
    }
}

/// The 8-point Gauss-Legendre rule on `[-1, 1]`: its positive nodes (the others are
/// their negatives)...
pub const GAUSS_NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
/// ...and their weights.
pub const GAUSS_WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// `Int_0^1 f(X) dX` by 64-panel, 8-point Gauss-Legendre quadrature: exact to rounding for
/// the smooth mode shapes of the first ten modes.
pub fn integrate(f: impl Fn(f64) -> f64) -> f64 {
    const PANELS: usize = 64;
    let h = 1.0 / PANELS as f64;
    let mut sum = 0.0;
    for p in 0..PANELS {
        let mid = (p as f64 + 0.5) * h;
        for (x, w) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS) {
            sum += w * (f(mid + 0.5 * h * x) + f(mid - 0.5 * h * x));
        }
    }
    0.5 * h * sum
}

/// The one-mode constants of the paper's eq. 43 and the first mode's tip values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeConstants {
    /// `a1 = Phi(1)`.
    pub a1: f64,
    /// `a2 = Int_0^1 (Phi(1) - Phi) dX`.
    pub a2: f64,
    /// `a3 = Phi(1)^2`.
    pub a3: f64,
    /// `a4 = Int_0^1 (Phi(1) - Phi)^2 dX`.
    pub a4: f64,
    /// `beta_1`.
    pub beta: f64,
    /// `beta_1^4`.
    pub beta4: f64,
    /// `Phi'(1)`.
    pub tip_slope: f64,
}

/// The constants of the first mode, computed once.
pub fn constants() -> &'static ModeConstants {
    static CONSTANTS: OnceLock<ModeConstants> = OnceLock::new();
    CONSTANTS.get_or_init(|| {
        let mode = CantileverMode::new(1);
        let tip = mode.tip();
        ModeConstants {
            a1: tip,
            a2: integrate(|x| tip - mode.shape(x)),
            a3: tip * tip,
            a4: integrate(|x| (tip - mode.shape(x)).powi(2)),
            beta: mode.beta,
            beta4: mode.beta.powi(4),
            tip_slope: mode.tip_slope(),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_mode_matches_model_md() {
        // docs/src/model.md: beta_1 = 1.8751040687, s = 0.7340955138, Phi(1) = 2,
        // Int Phi^2 = 1, Phi'(1) = 2.7530109693, beta_1^4 = 12.3623633683.
        let m = CantileverMode::new(1);
        assert!((m.beta - 1.875_104_068_7).abs() < 1e-10);
        assert!((m.sigma - 0.734_095_513_8).abs() < 1e-10);
        assert!((m.tip() - 2.0).abs() < 1e-12);
        assert!((integrate(|x| m.shape(x).powi(2)) - 1.0).abs() < 1e-12);
        assert!((m.tip_slope() - 2.753_010_969_3).abs() < 1e-9);
        assert!((constants().beta4 - 12.362_363_368_3).abs() < 1e-9);
    }

    #[test]
    fn eq43_constants_match_their_closed_forms() {
        // a2 = 2 - 2s/k, a4 = 5 - 8s/k (docs/src/model.md), from the closed-form integral
        // Int_0^1 Phi = 2s/k, against the quadrature.
        let m = CantileverMode::new(1);
        let c = constants();
        let r = m.sigma / m.beta;
        assert!((c.a2 - (2.0 - 2.0 * r)).abs() < 1e-12, "{}", c.a2);
        assert!((c.a4 - (5.0 - 8.0 * r)).abs() < 1e-12, "{}", c.a4);
        assert!((c.a2 - 1.217_008_244_0).abs() < 1e-9);
        assert!((c.a4 - 1.868_032_975_8).abs() < 1e-9);
    }

    #[test]
    fn higher_modes_are_normalised_and_orthogonal() {
        // Known roots 4.6940911, 7.8547574, 10.9955407, 14.1371684 (Blevins, Table 8-1).
        let known = [4.694_091_1, 7.854_757_4, 10.995_540_7, 14.137_168_4];
        let modes: Vec<_> = (1..=5).map(CantileverMode::new).collect();
        for (m, k) in modes[1..].iter().zip(known) {
            assert!((m.beta - k).abs() < 1e-6, "{} vs {k}", m.beta);
        }
        for (i, a) in modes.iter().enumerate() {
            assert!(
                (a.tip().abs() - 2.0).abs() < 1e-9,
                "mode {}: {}",
                i + 1,
                a.tip()
            );
            for (j, b) in modes.iter().enumerate() {
                let dot = integrate(|x| a.shape(x) * b.shape(x));
                let expect = if i == j { 1.0 } else { 0.0 };
                assert!((dot - expect).abs() < 1e-9, "<{i},{j}> = {dot}");
            }
        }
    }
}
