//! Appendix A: the projector Δ^{μν} = g^{μν} − u^μ u^ν. A1 and A2 as printed, line by line,
//! each underbraced value, the identities the appendix names without showing
//! (Δ^{μν}u_ν = 0, Δ^μ_μ = 3, symmetry) and the symmetric traceless projector
//! Δ^{μν}_{αβ} = ½(Δ^μ_α Δ^ν_β + Δ^μ_β Δ^ν_α) − ⅓ Δ^{μν} Δ_{αβ}.
//!
//! Tensors are matrices: rank 2 as 4×4 (row = first index), rank 4 as 16×16 with
//! row (μν) = 4μ + ν and column (αβ) = 4α + β. Rounding scales are the sums of the absolute
//! values of the products formed, which grow like γ⁴.

use super::terms::{Value, app_term};
use super::{Check, Entry, Line, Truth, line, side_claim};
use nalgebra::{DMatrix, Matrix4, Vector4};

/// A metric and a normalized timelike 4-velocity.
#[derive(Clone, Debug)]
pub struct AppCtx {
    pub metric: &'static str,
    /// g_{μν}
    pub g: Matrix4<f64>,
    /// g^{μν}
    pub ginv: Matrix4<f64>,
    /// u^μ
    pub u: Vector4<f64>,
    /// u_μ
    pub ul: Vector4<f64>,
    /// u^0 (u^τ), the Lorentz factor in the frame of the coordinates.
    pub gamma: f64,
}

impl AppCtx {
    /// Minkowski (t, x, y, z): u = γ(1, β n̂), |n̂| = 1.
    pub fn minkowski(gamma: f64, dir: [f64; 3]) -> Self {
        let g = Matrix4::from_diagonal(&Vector4::new(1.0, -1.0, -1.0, -1.0));
        Self::with(g, "Minkowski (t,x,y,z)", gamma, dir, 1.0)
    }

    /// Milne (τ, x, y, η), g = diag(1, −1, −1, −τ²): u^η = p n̂_3/τ so that u·u = 1.
    pub fn milne(gamma: f64, dir: [f64; 3], tau: f64) -> Self {
        let g = Matrix4::from_diagonal(&Vector4::new(1.0, -1.0, -1.0, -tau * tau));
        Self::with(g, "Milne (tau,x,y,eta)", gamma, dir, tau)
    }

    fn with(g: Matrix4<f64>, metric: &'static str, gamma: f64, dir: [f64; 3], eta_scale: f64) -> Self {
        let p = (gamma * gamma - 1.0).max(0.0).sqrt();
        let u = Vector4::new(gamma, p * dir[0], p * dir[1], p * dir[2] / eta_scale);
        let ginv = Matrix4::from_diagonal(&g.diagonal().map(|d| 1.0 / d));
        AppCtx { metric, ul: g * u, g, ginv, u, gamma }
    }

    /// Δ_{μν}
    pub fn delta_low(&self) -> Matrix4<f64> {
        self.g - self.ul * self.ul.transpose()
    }
    /// Δ^{μν}
    pub fn delta_up(&self) -> Matrix4<f64> {
        self.ginv - self.u * self.u.transpose()
    }
    /// Δ^μ_α = Δ^{μβ} g_{βα}
    pub fn delta_mixed(&self) -> Matrix4<f64> {
        self.delta_up() * self.g
    }
    /// Δ^{μν}_{αβ} as 16×16.
    pub fn traceless_projector(&self) -> DMatrix<f64> {
        let (d, up, low) = (self.delta_mixed(), self.delta_up(), self.delta_low());
        DMatrix::from_fn(16, 16, |r, c| {
            let (m, n, a, b) = (r / 4, r % 4, c / 4, c % 4);
            0.5 * (d[(m, a)] * d[(n, b)] + d[(m, b)] * d[(n, a)]) - up[(m, n)] * low[(a, b)] / 3.0
        })
    }
}

fn m4(m: Matrix4<f64>) -> DMatrix<f64> {
    DMatrix::from_iterator(4, 4, m.iter().copied())
}

/// The largest entry of |A|·|B|: the rounding scale of the product A·B.
fn product_scale(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a.abs() * b.abs()).amax()
}

fn contract(a: &Matrix4<f64>, b: &Matrix4<f64>) -> (Value, f64) {
    (Value::S(a.component_mul(b).sum()), a.abs().component_mul(&b.abs()).sum())
}

fn constant(x: f64) -> (Value, f64) {
    (Value::S(x), x.abs())
}

/// Entry-wise abs of the outer product u_a u_b (for scales of Δ).
fn delta_scales(c: &AppCtx) -> (Matrix4<f64>, Matrix4<f64>) {
    (c.g.abs() + (c.ul * c.ul.transpose()).abs(), c.ginv.abs() + (c.u * c.u.transpose()).abs())
}

// ---- A1 ------------------------------------------------------------------------------

fn a1_lhs(c: &AppCtx) -> (Value, f64) {
    let (v, _) = contract(&c.delta_low(), &c.delta_up());
    let (sl, su) = delta_scales(c);
    (v, sl.component_mul(&su).sum())
}

fn a1_gg(c: &AppCtx) -> (Value, f64) {
    contract(&c.g, &c.ginv)
}
fn a1_uu_g(c: &AppCtx) -> (Value, f64) {
    contract(&(c.ul * c.ul.transpose()), &c.ginv)
}
fn a1_g_uu(c: &AppCtx) -> (Value, f64) {
    contract(&c.g, &(c.u * c.u.transpose()))
}
fn a1_uuuu(c: &AppCtx) -> (Value, f64) {
    contract(&(c.ul * c.ul.transpose()), &(c.u * c.u.transpose()))
}
fn five(_: &AppCtx) -> (Value, f64) {
    constant(5.0)
}
fn four(_: &AppCtx) -> (Value, f64) {
    constant(4.0)
}
fn three(_: &AppCtx) -> (Value, f64) {
    constant(3.0)
}
fn one(_: &AppCtx) -> (Value, f64) {
    constant(1.0)
}
fn two_u_dot_u(c: &AppCtx) -> (Value, f64) {
    (Value::S(2.0 * c.u.dot(&c.ul)), 2.0 * c.u.abs().dot(&c.ul.abs()))
}

// ---- A2 ------------------------------------------------------------------------------

fn mat(m: Matrix4<f64>, scale: f64) -> (Value, f64) {
    (Value::M(m4(m)), scale)
}
fn a2_lhs(c: &AppCtx) -> (Value, f64) {
    let (sl, su) = delta_scales(c);
    mat(c.delta_low() * c.delta_up(), (sl * su).amax())
}
fn a2_g_ginv(c: &AppCtx) -> (Value, f64) {
    mat(c.g * c.ginv, (c.g.abs() * c.ginv.abs()).amax())
}
fn a2_uu_ginv(c: &AppCtx) -> (Value, f64) {
    let uu = c.ul * c.ul.transpose();
    mat(uu * c.ginv, (uu.abs() * c.ginv.abs()).amax())
}
fn a2_g_uu(c: &AppCtx) -> (Value, f64) {
    let uu = c.u * c.u.transpose();
    mat(c.g * uu, (c.g.abs() * uu.abs()).amax())
}
fn a2_uuuu(c: &AppCtx) -> (Value, f64) {
    let (a, b) = (c.ul * c.ul.transpose(), c.u * c.u.transpose());
    mat(a * b, (a.abs() * b.abs()).amax())
}
fn a2_identity(_: &AppCtx) -> (Value, f64) {
    mat(Matrix4::identity(), 1.0)
}
fn a2_u_low_u_up(c: &AppCtx) -> (Value, f64) {
    let m = c.ul * c.u.transpose();
    mat(m, m.amax())
}
fn a2_delta_mixed_lowered_first(c: &AppCtx) -> (Value, f64) {
    let (_, su) = delta_scales(c);
    mat(c.g * c.delta_up(), (c.g.abs() * su).amax())
}

// ---- identities ----------------------------------------------------------------------

fn zero_vec(_: &AppCtx) -> (Value, f64) {
    (Value::M(DMatrix::zeros(4, 1)), 0.0)
}
fn zero_4x4(_: &AppCtx) -> (Value, f64) {
    (Value::M(DMatrix::zeros(4, 4)), 0.0)
}
fn zero_16x16(_: &AppCtx) -> (Value, f64) {
    (Value::M(DMatrix::zeros(16, 16)), 0.0)
}
fn zero_1x16(_: &AppCtx) -> (Value, f64) {
    (Value::M(DMatrix::zeros(1, 16)), 0.0)
}
fn zero_4x16(_: &AppCtx) -> (Value, f64) {
    (Value::M(DMatrix::zeros(4, 16)), 0.0)
}
fn vec4(v: Vector4<f64>, scale: f64) -> (Value, f64) {
    (Value::M(DMatrix::from_iterator(4, 1, v.iter().copied())), scale)
}
fn orth_g_u(c: &AppCtx) -> (Value, f64) {
    let v = c.ginv * c.ul;
    vec4(v, (c.ginv.abs() * c.ul.abs()).amax())
}
fn orth_u_uu(c: &AppCtx) -> (Value, f64) {
    let v = c.u * c.u.dot(&c.ul);
    vec4(v, (c.u.abs() * c.u.abs().dot(&c.ul.abs())).amax())
}
fn trace_g(c: &AppCtx) -> (Value, f64) {
    let m = c.ginv * c.g;
    (Value::S(m.trace()), m.abs().trace())
}
fn u_dot_u(c: &AppCtx) -> (Value, f64) {
    (Value::S(c.u.dot(&c.ul)), c.u.abs().dot(&c.ul.abs()))
}
fn delta_up_m(c: &AppCtx) -> (Value, f64) {
    let (_, su) = delta_scales(c);
    mat(c.delta_up(), su.amax())
}
fn delta_up_t(c: &AppCtx) -> (Value, f64) {
    let (_, su) = delta_scales(c);
    mat(c.delta_up().transpose(), su.amax())
}
fn p_trace_dd(c: &AppCtx) -> (Value, f64) {
    let d = c.delta_mixed();
    (Value::S(0.5 * d.trace() * d.trace()), 0.5 * d.abs().trace().powi(2))
}
fn p_trace_d_dt(c: &AppCtx) -> (Value, f64) {
    let d = c.delta_mixed();
    (Value::S(0.5 * (d * d).trace()), 0.5 * (d.abs() * d.abs()).trace())
}
fn p_trace_delta_delta(c: &AppCtx) -> (Value, f64) {
    let (v, s) = contract(&c.delta_up(), &c.delta_low());
    (v.scale(1.0 / 3.0), s / 3.0)
}
fn p_squared(c: &AppCtx) -> (Value, f64) {
    let p = c.traceless_projector();
    let s = product_scale(&p, &p);
    (Value::M(&p * &p), s)
}
fn p_itself(c: &AppCtx) -> (Value, f64) {
    let p = c.traceless_projector();
    let s = p.amax();
    (Value::M(p), s)
}
/// g_{μν} contracted into the first pair: ½ g_μν D^μ_α D^ν_β (+ the α↔β twin), row 1×16.
fn traceless_part(c: &AppCtx, which: u8) -> (Value, f64) {
    let (d, up, low, g) = (c.delta_mixed(), c.delta_up(), c.delta_low(), c.g);
    let mut out = DMatrix::zeros(1, 16);
    let mut scale: f64 = 0.0;
    for a in 0..4 {
        for b in 0..4 {
            let (mut v, mut s) = (0.0, 0.0);
            for m in 0..4 {
                for n in 0..4 {
                    let t = match which {
                        0 => 0.5 * g[(m, n)] * d[(m, a)] * d[(n, b)],
                        1 => 0.5 * g[(m, n)] * d[(m, b)] * d[(n, a)],
                        _ => g[(m, n)] * up[(m, n)] * low[(a, b)] / 3.0,
                    };
                    v += t;
                    s += t.abs();
                }
            }
            out[(0, 4 * a + b)] = v;
            scale = scale.max(s);
        }
    }
    (Value::M(out), scale)
}
fn traceless_0(c: &AppCtx) -> (Value, f64) {
    traceless_part(c, 0)
}
fn traceless_1(c: &AppCtx) -> (Value, f64) {
    traceless_part(c, 1)
}
fn traceless_2(c: &AppCtx) -> (Value, f64) {
    traceless_part(c, 2)
}
/// u_μ Δ^{μν}_{αβ} expanded with u_μ D^μ_α = u_α − (u·u) u_α, so that each term is nonzero:
/// which = 0: ½(u_α D^ν_β + u_β D^ν_α); 1: ½(u·u)(u_α D^ν_β + u_β D^ν_α);
/// 2: ⅓ u^ν Δ_αβ; 3: ⅓ (u·u) u^ν Δ_αβ. Rows ν, columns (αβ).
fn orthogonal_part(c: &AppCtx, which: u8) -> (Value, f64) {
    let (d, low) = (c.delta_mixed(), c.delta_low());
    let uu = c.u.dot(&c.ul);
    // u·u = 1 carries a rounding of ε Σ|u^μ u_μ| ~ ε γ²: its scale, not its value, bounds it.
    let uu_scale = c.u.abs().dot(&c.ul.abs());
    let mut out = DMatrix::zeros(4, 16);
    let mut scale = DMatrix::zeros(4, 16);
    for n in 0..4 {
        for a in 0..4 {
            for b in 0..4 {
                let sym = 0.5 * (c.ul[a] * d[(n, b)] + c.ul[b] * d[(n, a)]);
                let third = c.u[n] * low[(a, b)] / 3.0;
                (out[(n, 4 * a + b)], scale[(n, 4 * a + b)]) = match which {
                    0 => (sym, sym.abs()),
                    1 => (uu * sym, uu_scale * sym.abs()),
                    2 => (third, third.abs()),
                    _ => (uu * third, uu_scale * third.abs()),
                };
            }
        }
    }
    (Value::M(out), scale.amax())
}
/// u_μ Δ^{μν}_{αβ} contracted directly from the 16×16 projector (rows ν).
fn orthogonal_direct(c: &AppCtx) -> (Value, f64) {
    let p = c.traceless_projector();
    let mut out = DMatrix::zeros(4, 16);
    let mut scale: f64 = 0.0;
    for n in 0..4 {
        for col in 0..16 {
            let terms = (0..4).map(|m| c.ul[m] * p[(4 * m + n, col)]);
            out[(n, col)] = terms.clone().sum();
            scale = scale.max(terms.map(f64::abs).sum());
        }
    }
    (Value::M(out), scale)
}
fn orthogonal_0(c: &AppCtx) -> (Value, f64) {
    orthogonal_part(c, 0)
}
fn orthogonal_1(c: &AppCtx) -> (Value, f64) {
    orthogonal_part(c, 1)
}
fn orthogonal_2(c: &AppCtx) -> (Value, f64) {
    orthogonal_part(c, 2)
}
fn orthogonal_3(c: &AppCtx) -> (Value, f64) {
    orthogonal_part(c, 3)
}

fn a1_lines() -> Vec<Line> {
    vec![
        line(
            r"(g_{\alpha\beta} - u_\alpha u_\beta) (g^{\alpha\beta} - u^\alpha u^\beta)",
            Truth::App(a1_lhs),
            vec![app_term(1.0, a1_lhs, r"(g_{\alpha\beta} - u_\alpha u_\beta) (g^{\alpha\beta} - u^\alpha u^\beta)")],
        ),
        line(
            r"g_{\alpha\beta} g^{\alpha\beta} - u_\alpha u_\beta g^{\alpha\beta} - u^\alpha u^\beta g_{\alpha\beta} + u_\alpha u_\beta u^\alpha u^\beta",
            Truth::App(a1_lhs),
            vec![
                app_term(1.0, a1_gg, r"g_{\alpha\beta} g^{\alpha\beta}"),
                app_term(-1.0, a1_uu_g, r"u_\alpha u_\beta g^{\alpha\beta}"),
                app_term(-1.0, a1_g_uu, r"u^\alpha u^\beta g_{\alpha\beta}"),
                app_term(1.0, a1_uuuu, r"u_\alpha u_\beta u^\alpha u^\beta"),
            ],
        ),
        side_claim(
            r"\underbrace{g_{\alpha\beta} g^{\alpha\beta}}_{=4}",
            Truth::App(four),
            vec![app_term(1.0, a1_gg, r"g_{\alpha\beta} g^{\alpha\beta}")],
        ),
        side_claim(
            r"\underbrace{u_\alpha u_\beta u^\alpha u^\beta}_{=1}",
            Truth::App(one),
            vec![app_term(1.0, a1_uuuu, r"u_\alpha u_\beta u^\alpha u^\beta")],
        ),
        line(
            r"5 - 2u^\alpha u_\alpha",
            Truth::App(a1_lhs),
            vec![app_term(1.0, five, "5"), app_term(-1.0, two_u_dot_u, r"2u^\alpha u_\alpha")],
        ),
        line("3", Truth::App(a1_lhs), vec![app_term(1.0, three, "3")]),
    ]
}

fn a2_lines() -> Vec<Line> {
    vec![
        line(
            r"(g_{\alpha\beta} - u_\alpha u_\beta) (g^{\beta\nu} - u^\beta u^\nu)",
            Truth::App(a2_lhs),
            vec![app_term(1.0, a2_lhs, r"(g_{\alpha\beta} - u_\alpha u_\beta) (g^{\beta\nu} - u^\beta u^\nu)")],
        ),
        line(
            r"g_{\alpha\beta} g^{\beta\nu} - u_\alpha u_\beta g^{\beta\nu} - u^\beta u^\nu g_{\alpha\beta} + u_\alpha u_\beta u^\beta u^\nu",
            Truth::App(a2_lhs),
            vec![
                app_term(1.0, a2_g_ginv, r"g_{\alpha\beta} g^{\beta\nu}"),
                app_term(-1.0, a2_uu_ginv, r"u_\alpha u_\beta g^{\beta\nu}"),
                app_term(-1.0, a2_g_uu, r"u^\beta u^\nu g_{\alpha\beta}"),
                app_term(1.0, a2_uuuu, r"u_\alpha u_\beta u^\beta u^\nu"),
            ],
        ),
        line(
            r"g_\alpha^\nu - u_\alpha u^\nu",
            Truth::App(a2_lhs),
            vec![app_term(1.0, a2_identity, r"g_\alpha^\nu"), app_term(-1.0, a2_u_low_u_up, r"u_\alpha u^\nu")],
        ),
        line(
            r"\Delta_\alpha^\nu",
            Truth::App(a2_lhs),
            vec![app_term(1.0, a2_delta_mixed_lowered_first, r"\Delta_\alpha^\nu")],
        ),
    ]
}

fn identity(id: &'static str, latex: &'static str, claim: &'static str, lines: Vec<Line>) -> Entry {
    Entry {
        id,
        numbered: false,
        latex,
        claim,
        reading: "Follows from Δ^{μν} = g^{μν} − u^μ u^ν with u·u = 1; the appendix names it (Eqs. 34–37, 146) without showing it.",
        check: Check::Lines(lines),
    }
}

pub fn entries() -> Vec<Entry> {
    vec![
        Entry {
            id: "A1",
            numbered: true,
            latex: r"\Delta_{\alpha\beta} \Delta^{\alpha\beta} = (g_{\alpha\beta} - u_\alpha u_\beta) (g^{\alpha\beta} - u^\alpha u^\beta) = \underbrace{g_{\alpha\beta} g^{\alpha\beta}}_{=4} - u_\alpha u_\beta g^{\alpha\beta} - u^\alpha u^\beta g_{\alpha\beta} + \underbrace{u_\alpha u_\beta u^\alpha u^\beta}_{=1} = 5 - 2u^\alpha u_\alpha = 3",
            claim: "The projector's full contraction is 3 (Eq. 34).",
            reading: "Δ_{αβ} = g_{αβ} − u_α u_β, u·u = 1, signature (+,−,−,−); each underbraced value is checked as a side claim.",
            check: Check::Lines(a1_lines()),
        },
        Entry {
            id: "A2",
            numbered: true,
            latex: r"\Delta_{\alpha\beta} \Delta^{\beta\nu} = (g_{\alpha\beta} - u_\alpha u_\beta) (g^{\beta\nu} - u^\beta u^\nu) = g_{\alpha\beta} g^{\beta\nu} - u_\alpha u_\beta g^{\beta\nu} - u^\beta u^\nu g_{\alpha\beta} + u_\alpha u_\beta u^\beta u^\nu = g_\alpha^\nu - u_\alpha u^\nu = \Delta_\alpha^\nu",
            claim: "The projector is idempotent (Eq. 35).",
            reading: "Free indices (α, ν) as a 4×4 matrix; Δ_α^ν = g_{αβ} Δ^{βν}.",
            check: Check::Lines(a2_lines()),
        },
        identity(
            "Delta.u=0",
            r"\Delta^{\mu\nu} u_\nu = g^{\mu\nu}u_\nu - u^\mu u^\nu u_\nu = 0",
            "Δ is orthogonal to u.",
            vec![line(
                r"g^{\mu\nu}u_\nu - u^\mu u^\nu u_\nu",
                Truth::App(zero_vec),
                vec![app_term(1.0, orth_g_u, r"g^{\mu\nu}u_\nu"), app_term(-1.0, orth_u_uu, r"u^\mu u^\nu u_\nu")],
            )],
        ),
        identity(
            "trace=3",
            r"\Delta^\mu_\mu = g^\mu_\mu - u^\mu u_\mu = 3",
            "Δ has trace 3.",
            vec![line(
                r"g^\mu_\mu - u^\mu u_\mu",
                Truth::App(three),
                vec![app_term(1.0, trace_g, r"g^\mu_\mu"), app_term(-1.0, u_dot_u, r"u^\mu u_\mu")],
            )],
        ),
        identity(
            "symmetric",
            r"\Delta^{\mu\nu} - \Delta^{\nu\mu} = 0",
            "Δ is symmetric.",
            vec![line(
                r"\Delta^{\mu\nu} - \Delta^{\nu\mu}",
                Truth::App(zero_4x4),
                vec![app_term(1.0, delta_up_m, r"\Delta^{\mu\nu}"), app_term(-1.0, delta_up_t, r"\Delta^{\nu\mu}")],
            )],
        ),
        identity(
            "P:trace=5",
            r"\Delta^{\mu\nu}_{\mu\nu} = \tfrac12(\Delta^\mu_\mu \Delta^\nu_\nu + \Delta^\mu_\nu \Delta^\nu_\mu) - \tfrac13 \Delta^{\mu\nu}\Delta_{\mu\nu} = 5",
            "The symmetric traceless projector has trace 5 (the five shear modes).",
            vec![line(
                r"\tfrac12\Delta^\mu_\mu \Delta^\nu_\nu + \tfrac12\Delta^\mu_\nu \Delta^\nu_\mu - \tfrac13 \Delta^{\mu\nu}\Delta_{\mu\nu}",
                Truth::App(five),
                vec![
                    app_term(1.0, p_trace_dd, r"\tfrac12\Delta^\mu_\mu \Delta^\nu_\nu"),
                    app_term(1.0, p_trace_d_dt, r"\tfrac12\Delta^\mu_\nu \Delta^\nu_\mu"),
                    app_term(-1.0, p_trace_delta_delta, r"\tfrac13 \Delta^{\mu\nu}\Delta_{\mu\nu}"),
                ],
            )],
        ),
        identity(
            "P:idempotent",
            r"\Delta^{\mu\nu}_{\alpha\beta}\Delta^{\alpha\beta}_{\rho\sigma} - \Delta^{\mu\nu}_{\rho\sigma} = 0",
            "The symmetric traceless projector is idempotent.",
            vec![line(
                r"\Delta^{\mu\nu}_{\alpha\beta}\Delta^{\alpha\beta}_{\rho\sigma} - \Delta^{\mu\nu}_{\rho\sigma}",
                Truth::App(zero_16x16),
                vec![
                    app_term(1.0, p_squared, r"\Delta^{\mu\nu}_{\alpha\beta}\Delta^{\alpha\beta}_{\rho\sigma}"),
                    app_term(-1.0, p_itself, r"\Delta^{\mu\nu}_{\rho\sigma}"),
                ],
            )],
        ),
        identity(
            "P:traceless",
            r"g_{\mu\nu}\Delta^{\mu\nu}_{\alpha\beta} = \tfrac12 g_{\mu\nu}\Delta^\mu_\alpha\Delta^\nu_\beta + \tfrac12 g_{\mu\nu}\Delta^\mu_\beta\Delta^\nu_\alpha - \tfrac13 g_{\mu\nu}\Delta^{\mu\nu}\Delta_{\alpha\beta} = 0",
            "The symmetric traceless projector is traceless.",
            vec![line(
                r"\tfrac12 g_{\mu\nu}\Delta^\mu_\alpha\Delta^\nu_\beta + \tfrac12 g_{\mu\nu}\Delta^\mu_\beta\Delta^\nu_\alpha - \tfrac13 g_{\mu\nu}\Delta^{\mu\nu}\Delta_{\alpha\beta}",
                Truth::App(zero_1x16),
                vec![
                    app_term(1.0, traceless_0, r"\tfrac12 g_{\mu\nu}\Delta^\mu_\alpha\Delta^\nu_\beta"),
                    app_term(1.0, traceless_1, r"\tfrac12 g_{\mu\nu}\Delta^\mu_\beta\Delta^\nu_\alpha"),
                    app_term(-1.0, traceless_2, r"\tfrac13 g_{\mu\nu}\Delta^{\mu\nu}\Delta_{\alpha\beta}"),
                ],
            )],
        ),
        identity(
            "P:orthogonal",
            r"u_\mu\Delta^{\mu\nu}_{\alpha\beta} = \tfrac12(u_\alpha\Delta^\nu_\beta + u_\beta\Delta^\nu_\alpha) - \tfrac12 (u\cdot u)(u_\alpha\Delta^\nu_\beta + u_\beta\Delta^\nu_\alpha) - \tfrac13 u^\nu\Delta_{\alpha\beta} + \tfrac13 (u\cdot u) u^\nu\Delta_{\alpha\beta} = 0",
            "The symmetric traceless projector is orthogonal to u (expanded with u_μΔ^μ_α = u_α − (u·u)u_α so that no term vanishes by itself).",
            vec![
                line(
                    r"u_\mu\Delta^{\mu\nu}_{\alpha\beta}",
                    Truth::App(zero_4x16),
                    vec![app_term(1.0, orthogonal_direct, r"u_\mu\Delta^{\mu\nu}_{\alpha\beta}")],
                ),
                line(
                    r"\tfrac12(u_\alpha\Delta^\nu_\beta + u_\beta\Delta^\nu_\alpha) - \tfrac12 (u\cdot u)(u_\alpha\Delta^\nu_\beta + u_\beta\Delta^\nu_\alpha) - \tfrac13 u^\nu\Delta_{\alpha\beta} + \tfrac13 (u\cdot u) u^\nu\Delta_{\alpha\beta}",
                    Truth::App(zero_4x16),
                    vec![
                        app_term(1.0, orthogonal_0, r"\tfrac12(u_\alpha\Delta^\nu_\beta + u_\beta\Delta^\nu_\alpha)"),
                        app_term(
                            -1.0,
                            orthogonal_1,
                            r"\tfrac12 (u\cdot u)(u_\alpha\Delta^\nu_\beta + u_\beta\Delta^\nu_\alpha)",
                        ),
                        app_term(-1.0, orthogonal_2, r"\tfrac13 u^\nu\Delta_{\alpha\beta}"),
                        app_term(1.0, orthogonal_3, r"\tfrac13 (u\cdot u) u^\nu\Delta_{\alpha\beta}"),
                    ],
                ),
            ],
        ),
    ]
}
