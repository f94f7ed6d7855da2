//! Section VIII, bulk viscosity: Eqs. 320–325 as printed, term by term.
//! s* = Σ ν_i (s/σ)_i(τ) W, checked on scenes with (s/σ)_i ≠ 1 and nonzero rates.

use super::ideal::{SUM_INDEX_READING, dvtilde_dtau_terms, spatial_gradient_lines, temporal_last_line};
use super::terms::{G::*, K, P::*, term};
use super::{Check, Domain, Entry, Group, Reading, Truth, line, single};

const FIRST_TERM_321: &str = r"\frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) \nabla_i W(|\mathbf{r} - \mathbf{r}_j|)";

fn first_term_321() -> super::terms::Term {
    term(1.0, &[InvTau, InvGamma], Some((&[SOverSigma], K::GradW)), FIRST_TERM_321)
}

fn first_line_323() -> super::Line {
    single(
        r"\frac{\partial}{\partial \tau} \left[\sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) W(|\mathbf{r} - \mathbf{r}_j|) \right]",
        Truth::Sph(DSStarDTau),
        &[DSStarDTau],
    )
}

pub fn entries() -> Vec<Entry> {
    let e = |id, latex, claim, reading, check| Entry {
        id,
        numbered: true,
        group: Group::BulkViscosity,
        latex,
        claim,
        reading,
        domain: Domain::Bulk,
        check,
        alternatives: Vec::new(),
    };
    let rate_line = |k, latex: &str| {
        line(
            r"\sum_i \nu_i \left[\frac{\partial}{\partial \tau} \left(\frac{s}{\sigma} \right)_i(t) \right] W(|\mathbf{r} - \mathbf{r}_j|) + \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) |\vec{v}| \cdot \nabla W(|\mathbf{r} - \mathbf{r}_j|)",
            Truth::Sph(DSStarDTau),
            vec![
                term(
                    1.0,
                    &[],
                    Some((&[SOverSigmaRate], K::W)),
                    r"\sum_i \nu_i \left[\frac{\partial}{\partial \tau} \left(\frac{s}{\sigma} \right)_i(t) \right] W(|\mathbf{r} - \mathbf{r}_j|)",
                ),
                term(1.0, &[], Some((&[SOverSigma], k)), latex),
            ],
        )
    };
    let mut entries = vec![
        e(
            "320",
            r"\nabla_\alpha T_\alpha = \left(\frac{\partial T_\alpha}{\partial x}, \frac{\partial T_\alpha}{\partial y} \right) = \frac{\partial T_\alpha}{\partial s} \nabla_\alpha s_\alpha = \frac{\partial T_\alpha}{\partial s} \nabla_\alpha \left(\frac{1}{\tau \gamma_\alpha} s_\alpha^* \right)",
            "As Eq. 309, with s* = Σ ν (s/σ) W.",
            "As Eq. 309.",
            Check::Lines(spatial_gradient_lines()),
        ),
        e(
            "321",
            r"\nabla_\alpha \left(\frac{1}{\tau \gamma_\alpha} s_\alpha^* \right) = \frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) \nabla_i W(|\mathbf{r} - \mathbf{r}_j|) - \frac{\nabla \gamma}{\tau \gamma_\alpha} \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) W(|\mathbf{r} - \mathbf{r}_j|) = \frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) \nabla_i W(|\mathbf{r} - \mathbf{r}_j|) - \frac{s^* \nabla \gamma}{\tau \gamma_\alpha} = \frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) \nabla_i W(|\mathbf{r} - \mathbf{r}_j|) - s \nabla \gamma",
            "The spatial gradient of s = s*/(τγ) with bulk viscosity; (s/σ)_i(t) has no spatial dependence.",
            SUM_INDEX_READING,
            Check::Lines(vec![
                line(
                    r"\frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) \nabla_i W(|\mathbf{r} - \mathbf{r}_j|) - \frac{\nabla \gamma}{\tau \gamma_\alpha} \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) W(|\mathbf{r} - \mathbf{r}_j|)",
                    Truth::Sph(GradS),
                    vec![
                        first_term_321(),
                        term(
                            -1.0,
                            &[GradGamma, InvTau, InvGamma],
                            Some((&[SOverSigma], K::W)),
                            r"\frac{\nabla \gamma}{\tau \gamma_\alpha} \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) W(|\mathbf{r} - \mathbf{r}_j|)",
                        ),
                    ],
                ),
                line(
                    r"\frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) \nabla_i W(|\mathbf{r} - \mathbf{r}_j|) - \frac{s^* \nabla \gamma}{\tau \gamma_\alpha}",
                    Truth::Sph(GradS),
                    vec![
                        first_term_321(),
                        term(
                            -1.0,
                            &[SStar, GradGamma, InvTau, InvGamma],
                            None,
                            r"\frac{s^* \nabla \gamma}{\tau \gamma_\alpha}",
                        ),
                    ],
                ),
                line(
                    r"\frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) \nabla_i W(|\mathbf{r} - \mathbf{r}_j|) - s \nabla \gamma",
                    Truth::Sph(GradS),
                    vec![first_term_321(), term(-1.0, &[S, GradGamma], None, r"s \nabla \gamma")],
                ),
            ]),
        ),
        e(
            "322",
            r"\frac{\partial T_\alpha}{\partial \tau} = \frac{\partial T_\alpha}{\partial s_\alpha} \left[s_\alpha \left(-\frac{1}{\tau} + \frac{1}{\gamma_\alpha} \frac{\partial \gamma}{\partial \tau} \right) + \frac{1}{\tau \gamma_\alpha} \frac{\partial s_\alpha^*}{\partial \tau} \right]",
            "The last line of Eq. 315, recalled for the bulk case.",
            "As Eq. 315.",
            Check::Lines(vec![temporal_last_line(
                r"\frac{\partial T_\alpha}{\partial s_\alpha} \left[s_\alpha \left(-\frac{1}{\tau} + \frac{1}{\gamma_\alpha} \frac{\partial \gamma}{\partial \tau} \right) + \frac{1}{\tau \gamma_\alpha} \frac{\partial s_\alpha^*}{\partial \tau} \right]",
            )]),
        ),
        e(
            "323",
            r"\frac{\partial s_\alpha^*}{\partial \tau} = \frac{\partial}{\partial \tau} \left[\sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) W(|\mathbf{r} - \mathbf{r}_j|) \right] = \sum_i \nu_i \left[\frac{\partial}{\partial \tau} \left(\frac{s}{\sigma} \right)_i(t) \right] W(|\mathbf{r} - \mathbf{r}_j|) + \sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) |\vec{v}| \cdot \nabla W(|\mathbf{r} - \mathbf{r}_j|)",
            "The time derivative of s* at a fixed field point with bulk viscosity.",
            "The printed |v⃗|·∇W dots a scalar into a vector. Chosen reading: the one scalar it can be, |v_i| times the radial derivative dW/d|r − r_i| (∇W of a radial kernel written as a scalar). Also checked: the reading v⃗_i·∇W of Eq. 316 (an alternative below); and the diagnosis's edit 'replace |v| by v⃗' turns one into the other.",
            Check::Lines(vec![
                first_line_323(),
                rate_line(
                    K::SpeedRadialW,
                    r"\sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) |\vec{v}| \cdot \nabla W(|\mathbf{r} - \mathbf{r}_j|)",
                ),
            ]),
        ),
        e(
            "324",
            r"\frac{d}{dt} \left(\frac{s}{\sigma} \right) = -\frac{1}{T} \frac{\Pi}{\sigma^*} \partial_\mu u^\mu",
            "The rate of (s/σ) under bulk viscosity.",
            "Recalled from Eq. 139, outside the excerpt.",
            Check::NotCheckable(
                "rests on Eq. 139, outside the excerpt, and on the bulk pressure Π and the expansion rate ∂_μu^μ, which the scene model does not contain: a scene gives (s/σ)'_i as data (DESIGN.md).",
            ),
        ),
        e(
            "325",
            r"\frac{\partial \gamma}{\partial \tau} = \left[\frac{\tilde{v}}{(1 - \tilde{v}^2)^{3/2}} \right] \left\{ \sum_i \nu_i \frac{1}{\sigma_i} \frac{\partial |\vec{v}|}{\partial \tau} W(|\mathbf{r} - \mathbf{r}_j|) + \sum_i \nu_i \frac{|\vec{v}|}{\sigma_i} \vec{v} \cdot \nabla W(|\mathbf{r} - \mathbf{r}_j|) - \sum_i \nu_i \frac{|\vec{v}|}{\sigma_i^2} \frac{\partial \sigma_i}{\partial \tau} W(|\mathbf{r} - \mathbf{r}_j|) \right\}",
            "Eqs. 318 and 319 combined.",
            "As Eq. 319; the braces are distributed over the prefactor.",
            Check::Lines(vec![line(
                r"\left[\frac{\tilde{v}}{(1 - \tilde{v}^2)^{3/2}} \right] \left\{ \sum_i \nu_i \frac{1}{\sigma_i} \frac{\partial |\vec{v}|}{\partial \tau} W(|\mathbf{r} - \mathbf{r}_j|) + \sum_i \nu_i \frac{|\vec{v}|}{\sigma_i} \vec{v} \cdot \nabla W(|\mathbf{r} - \mathbf{r}_j|) - \sum_i \nu_i \frac{|\vec{v}|}{\sigma_i^2} \frac{\partial \sigma_i}{\partial \tau} W(|\mathbf{r} - \mathbf{r}_j|) \right\}",
                Truth::Sph(DGammaDTau),
                dvtilde_dtau_terms(&[VtildeFactor], r"\left[\frac{\tilde{v}}{(1 - \tilde{v}^2)^{3/2}} \right]"),
            )]),
        ),
    ];
    let alt_323 = Reading {
        name: "|v⃗|·∇W read as v⃗·∇W (as in Eq. 316)",
        lines: vec![
            first_line_323(),
            rate_line(
                K::VelDotGradW,
                r"\sum_i \nu_i \left(\frac{s}{\sigma} \right)_i(t) \vec{v} \cdot \nabla W(|\mathbf{r} - \mathbf{r}_j|)",
            ),
        ],
    };
    entries.iter_mut().find(|e| e.id == "323").expect("323").alternatives.push(alt_323);
    entries
}
