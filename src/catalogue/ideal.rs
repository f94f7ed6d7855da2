//! Section VII A, the ideal case: Eqs. 309–319 as printed, term by term.
//! (s/σ)_i = 1, so s* = σ*; checked on ideal scenes.

use super::terms::{G::*, K, P::*, term};
use super::{Check, Domain, Entry, Group, Line, Truth, line, side_claim, single};

/// The reading of sums printed as Σ_i ν_i … W(|r − r_j|) (index j where i is meant).
pub const SUM_INDEX_READING: &str = "Sums printed Σ_i ν_i … W(|r − r_j|) run over particles i with kernel W(|r − r_i|) (the j is read as i). ∇ and ∇_i W are the gradient with respect to the field point r at fixed τ (DESIGN.md); reading ∇_i as ∂/∂r_i, the particle position, flips every kernel gradient and is reported as the other convention. Unsubscripted |v⃗|, v⃗ and σ inside a sum over i are particle i's.";

/// The first term of both lines of Eq. 313.
fn first_term_313() -> super::terms::Term {
    term(
        1.0,
        &[InvTau, InvGamma],
        Some((&[], K::GradW)),
        r"\frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \nabla_i W(|\mathbf{r} - \mathbf{r}_j|)",
    )
}

/// Eq. 309 (and 320): the spatial gradient of T.
pub fn spatial_gradient_lines() -> Vec<Line> {
    vec![
        single(
            r"\left(\frac{\partial T_\alpha}{\partial x}, \frac{\partial T_\alpha}{\partial y} \right)",
            Truth::Sph(GradT),
            &[GradT],
        ),
        single(r"\frac{\partial T_\alpha}{\partial s} \nabla_\alpha s_\alpha", Truth::Sph(GradT), &[DTdS, GradS]),
        single(
            r"\frac{\partial T_\alpha}{\partial s} \nabla_\alpha \left(\frac{1}{\tau \gamma_\alpha} s_\alpha^* \right)",
            Truth::Sph(GradT),
            &[DTdS, GradOfSStarOverTauGamma],
        ),
    ]
}

/// The last line of Eq. 315, printed again as Eq. 322.
pub fn temporal_last_line(latex: &str) -> Line {
    line(
        latex,
        Truth::Sph(DTdTau),
        vec![
            term(
                -1.0,
                &[DTdS, S, InvTau],
                None,
                r"\frac{\partial T_\alpha}{\partial s_\alpha} s_\alpha \frac{1}{\tau}",
            ),
            term(
                1.0,
                &[DTdS, S, InvGamma, DGammaDTau],
                None,
                r"\frac{\partial T_\alpha}{\partial s_\alpha} s_\alpha \frac{1}{\gamma_\alpha} \frac{\partial \gamma}{\partial \tau}",
            ),
            term(
                1.0,
                &[DTdS, InvTau, InvGamma, DSStarDTau],
                None,
                r"\frac{\partial T_\alpha}{\partial s_\alpha} \frac{1}{\tau \gamma_\alpha} \frac{\partial s_\alpha^*}{\partial \tau}",
            ),
        ],
    )
}

/// The braces of Eq. 319 (and 325), each term times `prefix`.
pub fn dvtilde_dtau_terms(prefix: &[super::terms::G], prefix_latex: &str) -> Vec<super::terms::Term> {
    vec![
        term(
            1.0,
            prefix,
            Some((&[InvSigmaI, SpeedRate], K::W)),
            &format!(
                r"{prefix_latex}\sum_i \nu_i \frac{{1}}{{\sigma_i}} \frac{{\partial |\vec{{v}}|}}{{\partial \tau}} W(|\mathbf{{r}} - \mathbf{{r}}_j|)"
            ),
        ),
        term(
            1.0,
            prefix,
            Some((&[Speed, InvSigmaI], K::VelDotGradW)),
            &format!(
                r"{prefix_latex}\sum_i \nu_i \frac{{|\vec{{v}}|}}{{\sigma_i}} \vec{{v}} \cdot \nabla W(|\mathbf{{r}} - \mathbf{{r}}_j|)"
            ),
        ),
        term(
            -1.0,
            prefix,
            Some((&[Speed, InvSigmaI2, SigmaIRate], K::W)),
            &format!(
                r"{prefix_latex}\sum_i \nu_i \frac{{|\vec{{v}}|}}{{\sigma_i^2}} \frac{{\partial \sigma_i}}{{\partial \tau}} W(|\mathbf{{r}} - \mathbf{{r}}_j|)"
            ),
        ),
    ]
}

pub fn entries() -> Vec<Entry> {
    let e = |id, latex, claim, reading, check| Entry {
        id,
        numbered: true,
        group: Group::IdealCase,
        latex,
        claim,
        reading,
        domain: Domain::Ideal,
        check,
        alternatives: Vec::new(),
    };
    vec![
        e(
            "309",
            r"\nabla_\alpha T_\alpha = \left(\frac{\partial T_\alpha}{\partial x}, \frac{\partial T_\alpha}{\partial y} \right) = \frac{\partial T_\alpha}{\partial s} \nabla_\alpha s_\alpha = \frac{\partial T_\alpha}{\partial s} \nabla_\alpha \left(\frac{1}{\tau \gamma_\alpha} s_\alpha^* \right)",
            "The spatial gradient of T by the chain rule through s = s*/(τγ).",
            "∇_α is the gradient with respect to the field point at fixed τ; line 3's ∇(s*/(τγ)) is formed by the quotient rule from the reference ∇s* and ∇γ.",
            Check::Lines(spatial_gradient_lines()),
        ),
        e(
            "310",
            r"\tilde{v}_j = \sum_i \nu_i \frac{|\mathbf{v}_i|}{\sigma_i} W(|\mathbf{r}_i - \mathbf{r}_j|)",
            "Definition of the speed field ṽ.",
            "ṽ_j at particle j is extended to the field point r (r_j → r), as the text asks for a continuous field; σ_i is particle i's own SPH density. Checked: the printed sum equals the ṽ that the rest of the excerpt differentiates.",
            Check::Lines(vec![line(
                r"\sum_i \nu_i \frac{|\mathbf{v}_i|}{\sigma_i} W(|\mathbf{r}_i - \mathbf{r}_j|)",
                Truth::Sph(Vtilde),
                vec![term(
                    1.0,
                    &[],
                    Some((&[Speed, InvSigmaI], K::W)),
                    r"\sum_i \nu_i \frac{|\mathbf{v}_i|}{\sigma_i} W(|\mathbf{r}_i - \mathbf{r}_j|)",
                )],
            )]),
        ),
        e(
            "311",
            r"\gamma = \frac{1}{\sqrt{1 - \tilde{v}^2}}",
            "Definition of the field γ from ṽ.",
            "γ is the field built from ṽ (not particle α's own 1/sqrt(1 − |v_α|²), which differs from γ(r_α) in general). Checked: the printed form equals the γ the rest of the excerpt differentiates.",
            Check::Lines(vec![single(r"\frac{1}{\sqrt{1 - \tilde{v}^2}}", Truth::Sph(Gamma), &[GammaOfVtilde])]),
        ),
        e(
            "312",
            r"\nu_i = \left(\frac{s}{\sigma} \right)_i (t = t_0)",
            "The SPH weights are fixed by (s/σ) at the initial time and are constant.",
            "A statement about how the weights were chosen at t0, an initial condition.",
            Check::NotCheckable(
                "an initial condition for choosing the weights, not a consequence of the definitions: DESIGN.md takes ν_i as an independent constant weight (its constancy holds by construction), and the scene file gives ν_i and (s/σ)_i separately. Taken literally with (s/σ)_i = 1 (Eqs. 316–317) it would force every ν_i = 1, which Eq. 316's Σ ν_i W does not assume.",
            ),
        ),
        e(
            "313",
            r"\nabla_\alpha \left(\frac{1}{\tau \gamma_\alpha} s_\alpha^* \right) = \frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \nabla_i W(|\mathbf{r} - \mathbf{r}_j|) - \frac{\nabla \gamma}{\tau \gamma_\alpha} \sum_i \nu_i W(|\mathbf{r} - \mathbf{r}_j|) = \frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \nabla_i W(|\mathbf{r} - \mathbf{r}_j|) - s \nabla \gamma",
            "The spatial gradient of s = s*/(τγ) in the ideal case (s* = σ* = Σ ν W).",
            SUM_INDEX_READING,
            Check::Lines(vec![
                line(
                    r"\frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \nabla_i W(|\mathbf{r} - \mathbf{r}_j|) - \frac{\nabla \gamma}{\tau \gamma_\alpha} \sum_i \nu_i W(|\mathbf{r} - \mathbf{r}_j|)",
                    Truth::Sph(GradS),
                    vec![
                        first_term_313(),
                        term(
                            -1.0,
                            &[GradGamma, InvTau, InvGamma],
                            Some((&[], K::W)),
                            r"\frac{\nabla \gamma}{\tau \gamma_\alpha} \sum_i \nu_i W(|\mathbf{r} - \mathbf{r}_j|)",
                        ),
                    ],
                ),
                line(
                    r"\frac{1}{\tau \gamma_\alpha} \sum_i \nu_i \nabla_i W(|\mathbf{r} - \mathbf{r}_j|) - s \nabla \gamma",
                    Truth::Sph(GradS),
                    vec![first_term_313(), term(-1.0, &[S, GradGamma], None, r"s \nabla \gamma")],
                ),
            ]),
        ),
        e(
            "314",
            r"\nabla \gamma = \left[\frac{\tilde{v}}{(1 - \tilde{v}^2)^{3/2}} \right] \nabla \tilde{v}, \quad \nabla \tilde{v} = \sum_i \nu_i \frac{1}{\sigma_i} \frac{\partial |\mathbf{v}_i|}{\partial \tau} \nabla W(|\mathbf{r} - \mathbf{r}_j|) - \left[\sum_i \nu_i \frac{|\vec{v}|}{\sigma_i^2} \left(\sum_i \nu_i \nabla W(|\mathbf{r} - \mathbf{r}_j|) \right) W(|\mathbf{r} - \mathbf{r}_j|) \right]",
            "The spatial gradients of γ and of ṽ.",
            "As Eq. 313; the nested sum re-uses the index i and is read as a separate index j, Σ_j ν_j ∇W(|r − r_j|) = ∇σ*(r), multiplying W(|r − r_i|) inside the outer sum. The second line is a separate claim (∇ṽ), not a continuation of the first.",
            Check::Lines(vec![
                single(
                    r"\left[\frac{\tilde{v}}{(1 - \tilde{v}^2)^{3/2}} \right] \nabla \tilde{v}",
                    Truth::Sph(GradGamma),
                    &[VtildeFactor, GradVtilde],
                ),
                side_claim(
                    r"\sum_i \nu_i \frac{1}{\sigma_i} \frac{\partial |\mathbf{v}_i|}{\partial \tau} \nabla W(|\mathbf{r} - \mathbf{r}_j|) - \left[\sum_i \nu_i \frac{|\vec{v}|}{\sigma_i^2} \left(\sum_i \nu_i \nabla W(|\mathbf{r} - \mathbf{r}_j|) \right) W(|\mathbf{r} - \mathbf{r}_j|) \right]",
                    Truth::Sph(GradVtilde),
                    vec![
                        term(
                            1.0,
                            &[],
                            Some((&[InvSigmaI, SpeedRate], K::GradW)),
                            r"\sum_i \nu_i \frac{1}{\sigma_i} \frac{\partial |\mathbf{v}_i|}{\partial \tau} \nabla W(|\mathbf{r} - \mathbf{r}_j|)",
                        ),
                        term(
                            -1.0,
                            &[],
                            Some((&[Speed, InvSigmaI2], K::GradSigmaStarW)),
                            r"\left[\sum_i \nu_i \frac{|\vec{v}|}{\sigma_i^2} \left(\sum_i \nu_i \nabla W(|\mathbf{r} - \mathbf{r}_j|) \right) W(|\mathbf{r} - \mathbf{r}_j|) \right]",
                        ),
                    ],
                ),
            ]),
        ),
        e(
            "315",
            r"\frac{\partial T_\alpha}{\partial \tau} = \frac{\partial T_\alpha}{\partial s_\alpha} \frac{\partial s_\alpha}{\partial \tau} = \frac{\partial T_\alpha}{\partial s_\alpha} \frac{\partial}{\partial \tau} \left[\frac{1}{\tau \gamma_\alpha} s_\alpha^* \right] = \frac{\partial T_\alpha}{\partial s_\alpha} \left[-\frac{s_\alpha^*}{\gamma_\alpha \tau^2} + \frac{s_\alpha^*}{\tau \gamma_\alpha^2} \frac{\partial \gamma}{\partial \tau} + \frac{1}{\tau \gamma_\alpha} \frac{\partial s_\alpha^*}{\partial \tau} \right] = \frac{\partial T_\alpha}{\partial s_\alpha} \left[s_\alpha \left(-\frac{1}{\tau} + \frac{1}{\gamma_\alpha} \frac{\partial \gamma}{\partial \tau} \right) + \frac{1}{\tau \gamma_\alpha} \frac{\partial s_\alpha^*}{\partial \tau} \right]",
            "The time derivative of T through s = s*/(τγ).",
            "∂/∂τ at fixed field point. The brackets are distributed over ∂T/∂s, one term each; line 2's ∂τ(s*/(τγ)) is formed by the quotient rule from the reference ∂τs*, ∂τγ.",
            Check::Lines(vec![
                single(
                    r"\frac{\partial T_\alpha}{\partial s_\alpha} \frac{\partial s_\alpha}{\partial \tau}",
                    Truth::Sph(DTdTau),
                    &[DTdS, DsDTau],
                ),
                single(
                    r"\frac{\partial T_\alpha}{\partial s_\alpha} \frac{\partial}{\partial \tau} \left[\frac{1}{\tau \gamma_\alpha} s_\alpha^* \right]",
                    Truth::Sph(DTdTau),
                    &[DTdS, DTauOfSStarOverTauGamma],
                ),
                line(
                    r"\frac{\partial T_\alpha}{\partial s_\alpha} \left[-\frac{s_\alpha^*}{\gamma_\alpha \tau^2} + \frac{s_\alpha^*}{\tau \gamma_\alpha^2} \frac{\partial \gamma}{\partial \tau} + \frac{1}{\tau \gamma_\alpha} \frac{\partial s_\alpha^*}{\partial \tau} \right]",
                    Truth::Sph(DTdTau),
                    vec![
                        term(
                            -1.0,
                            &[DTdS, SStar, InvGamma, InvTau2],
                            None,
                            r"\frac{\partial T_\alpha}{\partial s_\alpha} \frac{s_\alpha^*}{\gamma_\alpha \tau^2}",
                        ),
                        term(
                            1.0,
                            &[DTdS, SStar, InvTau, InvGamma2, DGammaDTau],
                            None,
                            r"\frac{\partial T_\alpha}{\partial s_\alpha} \frac{s_\alpha^*}{\tau \gamma_\alpha^2} \frac{\partial \gamma}{\partial \tau}",
                        ),
                        term(
                            1.0,
                            &[DTdS, InvTau, InvGamma, DSStarDTau],
                            None,
                            r"\frac{\partial T_\alpha}{\partial s_\alpha} \frac{1}{\tau \gamma_\alpha} \frac{\partial s_\alpha^*}{\partial \tau}",
                        ),
                    ],
                ),
                temporal_last_line(
                    r"\frac{\partial T_\alpha}{\partial s_\alpha} \left[s_\alpha \left(-\frac{1}{\tau} + \frac{1}{\gamma_\alpha} \frac{\partial \gamma}{\partial \tau} \right) + \frac{1}{\tau \gamma_\alpha} \frac{\partial s_\alpha^*}{\partial \tau} \right]",
                ),
            ]),
        ),
        e(
            "316",
            r"s_\alpha^* = \sigma_\alpha^* = \sum_i \nu_i W(|\mathbf{r} - \mathbf{r}_j|), \quad \frac{\partial s_\alpha^*}{\partial \tau} = \frac{\partial \sigma_\alpha^*}{\partial \tau} = \sum_{\alpha=1}^{N_{SPH}} \nu_\alpha \frac{d\vec{r}_\alpha}{d\tau} \cdot \nabla W(|\mathbf{r} - \mathbf{r}_\alpha|) = \sum_{\alpha=1}^{N_{SPH}} \nu_\alpha \vec{v}_\alpha \cdot \nabla W(|\mathbf{r} - \mathbf{r}_\alpha|)",
            "In the ideal case s* = σ*, and its time derivative at a fixed field point.",
            "∇W(|r − r_α|) is the gradient with respect to the field point r (DESIGN.md); dr_α/dτ = v_α(τ). The first two lines and the last three are separate chains (values, then τ-derivatives).",
            Check::Lines(vec![
                single(r"\sigma_\alpha^*", Truth::Sph(SStar), &[SigmaStar]),
                line(
                    r"\sum_i \nu_i W(|\mathbf{r} - \mathbf{r}_j|)",
                    Truth::Sph(SStar),
                    vec![term(1.0, &[], Some((&[], K::W)), r"\sum_i \nu_i W(|\mathbf{r} - \mathbf{r}_j|)")],
                ),
                side_claim(
                    r"\frac{\partial \sigma_\alpha^*}{\partial \tau}",
                    Truth::Sph(DSStarDTau),
                    vec![term(1.0, &[DSigmaStarDTau], None, r"\frac{\partial \sigma_\alpha^*}{\partial \tau}")],
                ),
                line(
                    r"\sum_{\alpha=1}^{N_{SPH}} \nu_\alpha \frac{d\vec{r}_\alpha}{d\tau} \cdot \nabla W(|\mathbf{r} - \mathbf{r}_\alpha|)",
                    Truth::Sph(DSStarDTau),
                    vec![term(
                        1.0,
                        &[],
                        Some((&[], K::VelDotGradW)),
                        r"\sum_{\alpha} \nu_\alpha \frac{d\vec{r}_\alpha}{d\tau} \cdot \nabla W(|\mathbf{r} - \mathbf{r}_\alpha|)",
                    )],
                ),
                line(
                    r"\sum_{\alpha=1}^{N_{SPH}} \nu_\alpha \vec{v}_\alpha \cdot \nabla W(|\mathbf{r} - \mathbf{r}_\alpha|)",
                    Truth::Sph(DSStarDTau),
                    vec![term(
                        1.0,
                        &[],
                        Some((&[], K::VelDotGradW)),
                        r"\sum_{\alpha} \nu_\alpha \vec{v}_\alpha \cdot \nabla W(|\mathbf{r} - \mathbf{r}_\alpha|)",
                    )],
                ),
            ]),
        ),
        e(
            "317",
            r"s = \frac{s_\alpha^*}{\gamma_\alpha} = \frac{\sigma_\alpha^*}{\gamma_\alpha} \left(\frac{s}{\sigma} \right)_i",
            "A second expression for s, restating s = s*/(τγ) of Eq. 309.",
            "(s/σ)_i = 1 as the text states for the ideal case. Checked for consistency with s = s*/(τγ), the form Eqs. 309, 313 and 315 use.",
            Check::Lines(vec![
                single(r"\frac{s_\alpha^*}{\gamma_\alpha}", Truth::Sph(S), &[SStar, InvGamma]),
                single(
                    r"\frac{\sigma_\alpha^*}{\gamma_\alpha} \left(\frac{s}{\sigma} \right)_i",
                    Truth::Sph(S),
                    &[SigmaStar, InvGamma],
                ),
            ]),
        ),
        e(
            "318",
            r"\frac{\partial \gamma}{\partial \tau} = \left[\frac{\tilde{v}}{(1 - \tilde{v}^2)^{3/2}} \right] \frac{\partial \tilde{v}}{\partial \tau}",
            "The time derivative of γ.",
            "∂/∂τ at fixed field point.",
            Check::Lines(vec![single(
                r"\left[\frac{\tilde{v}}{(1 - \tilde{v}^2)^{3/2}} \right] \frac{\partial \tilde{v}}{\partial \tau}",
                Truth::Sph(DGammaDTau),
                &[VtildeFactor, DVtildeDTau],
            )]),
        ),
        e(
            "319",
            r"\frac{\partial \tilde{v}}{\partial \tau} = \sum_i \nu_i \frac{1}{\sigma_i} \frac{\partial |\vec{v}|}{\partial \tau} W(|\mathbf{r} - \mathbf{r}_j|) + \sum_i \nu_i \frac{|\vec{v}|}{\sigma_i} \vec{v} \cdot \nabla W(|\mathbf{r} - \mathbf{r}_j|) - \sum_i \nu_i \frac{|\vec{v}|}{\sigma_i^2} \frac{\partial \sigma_i}{\partial \tau} W(|\mathbf{r} - \mathbf{r}_j|)",
            "The time derivative of ṽ at a fixed field point.",
            SUM_INDEX_READING,
            Check::Lines(vec![line(
                r"\sum_i \nu_i \frac{1}{\sigma_i} \frac{\partial |\vec{v}|}{\partial \tau} W(|\mathbf{r} - \mathbf{r}_j|) + \sum_i \nu_i \frac{|\vec{v}|}{\sigma_i} \vec{v} \cdot \nabla W(|\mathbf{r} - \mathbf{r}_j|) - \sum_i \nu_i \frac{|\vec{v}|}{\sigma_i^2} \frac{\partial \sigma_i}{\partial \tau} W(|\mathbf{r} - \mathbf{r}_j|)",
                Truth::Sph(DVtildeDTau),
                dvtilde_dtau_terms(&[], ""),
            )]),
        ),
    ]
}
