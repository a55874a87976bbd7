//! Warnings: valid inputs that are probably not what was meant, and solutions that say so. Each
//! warning has a stable [`WarningCode`] and a sentence that names the quantity, its value and what
//! to give instead. They are pure functions of the inputs and the solution, so the service, the
//! command line and any other front end (a Python binding on this crate) give the same ones.
//!
//! - [`WarningCode::FrontForceForPaperBody`]: `front_force_end` is the paper's 720.4126 N, which
//!   belongs to its 70 kg at 10 m/s², with another mass or gravity.
//! - [`WarningCode::StartRateForPaperGeometry`]: `theta_dot_rear_start` is the paper's
//!   −1.0854 rad/s, which is 1.2 m/s only at its hip height and start angle.
//! - [`WarningCode::AngleLooksLikeDegrees`]: a leg angle of at least [`DEGREES_LIKE_ANGLE`] rad,
//!   a lean no walking leg has, and likely degrees.
//! - [`WarningCode::RearLegLoadedAtEnd`]: the DSP ends with the rear leg still carrying more than
//!   [`REAR_LOAD_SHARE_AT_END`] of the body's weight: the front force does not take the body over.
//! - [`WarningCode::PaperGravityForSubject`]: `gravity` is the paper's 10 m/s² while the mass or
//!   the hip height differ from its 70 kg and 1 m: another body, still under the paper's rounded
//!   gravity.
//! - [`WarningCode::MassLooksLikeGrams`]: a mass of at least [`GRAMS_LIKE_MASS`] kg, more than
//!   any walking subject, and likely grams.
//! - [`WarningCode::SpeedLooksLikeKmPerHour`]: a speed above [`WALKING_SPEED_MAX`] m/s (faster
//!   than people walk) whose value read as km/h, at most [`WALKING_SPEED_MAX`] m/s, is a walking
//!   speed.
//!
//! - [`WarningCode::OptimumOnConstraintEdge`], [`WarningCode::OptimumOnBound`],
//!   [`WarningCode::ObjectiveFlat`], [`WarningCode::StartsDisagree`]: an optimisation's answer
//!   that is not an interior optimum the starts agree on ([`of_optimum`], from its
//!   [`Diagnosis`]), each with what was measured.
//!
//! - [`WarningCode::NoPeriodicGaitForTrace`]: a force-plate trace's subject, given a walking
//!   speed, has no periodic gait at it with the measured DSP share (the front end words it, with
//!   the subject and the gait's own reason).
//!
//! The last two of the inputs' are also given for a subject's mass and walking speed outside the DSP's inputs
//! (a gait's subject, target or sweep, a trace's settings): [`mass_looks_like_grams`] and
//! [`speed_looks_like_km_per_hour`] take the quantity's name and leave `parameter` empty, for the
//! front end to name its field.

use super::params::{FrontForceEnd, Parameter, Params, ParamsInput, number};
use super::solution::Solution;
use super::studies::optimize::{Diagnosis, Optimum, Outcome, Probe, Side};
use super::studies::study::Output;

/// The share of body weight above which a rear leg still loaded at the end of the DSP is
/// warned about (the paper's own case ends at 2.1 %).
pub const REAR_LOAD_SHARE_AT_END: f64 = 0.05;

/// The leg angle, rad (57.3°), from which an angle reads like degrees rather than a walking lean.
pub const DEGREES_LIKE_ANGLE: f64 = 1.0;

/// The mass, kg, from which a mass reads like grams: a tonne, more than any walking subject.
pub const GRAMS_LIKE_MASS: f64 = 1000.0;

/// The fastest walking speed, m/s: people change to running near 2 m/s, and a speed above this
/// that is a walking speed when read as km/h (at most this once divided by 3.6, so 2.5 to 9) is
/// warned about.
pub const WALKING_SPEED_MAX: f64 = 2.5;

/// What a warning is about; [`Self::code`] is its stable name on every wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum WarningCode {
    /// The paper's `front_force_end` with another mass or gravity.
    FrontForceForPaperBody,
    /// The paper's `theta_dot_rear_start` with another hip height or start angle.
    StartRateForPaperGeometry,
    /// A leg angle that looks like degrees.
    AngleLooksLikeDegrees,
    /// The rear leg still loaded when the DSP ends.
    RearLegLoadedAtEnd,
    /// The paper's gravity with another mass or hip height.
    PaperGravityForSubject,
    /// A mass that looks like grams.
    MassLooksLikeGrams,
    /// A speed that looks like km/h.
    SpeedLooksLikeKmPerHour,
    /// An optimum on the edge of a constraint.
    OptimumOnConstraintEdge,
    /// An optimum on a bound of an input.
    OptimumOnBound,
    /// A flat objective.
    ObjectiveFlat,
    /// The starts of an optimisation end apart.
    StartsDisagree,
    /// A trace's subject has no periodic gait at its walking speed and measured DSP share.
    NoPeriodicGaitForTrace,
}

impl WarningCode {
    /// Every code.
    pub const ALL: [WarningCode; 12] = [
        WarningCode::FrontForceForPaperBody,
        WarningCode::StartRateForPaperGeometry,
        WarningCode::AngleLooksLikeDegrees,
        WarningCode::RearLegLoadedAtEnd,
        WarningCode::PaperGravityForSubject,
        WarningCode::MassLooksLikeGrams,
        WarningCode::SpeedLooksLikeKmPerHour,
        WarningCode::OptimumOnConstraintEdge,
        WarningCode::OptimumOnBound,
        WarningCode::ObjectiveFlat,
        WarningCode::StartsDisagree,
        WarningCode::NoPeriodicGaitForTrace,
    ];

    /// The stable name: never changes once released.
    pub const fn code(self) -> &'static str {
        match self {
            WarningCode::FrontForceForPaperBody => "front_force_end_for_paper_body",
            WarningCode::StartRateForPaperGeometry => "theta_dot_for_paper_geometry",
            WarningCode::AngleLooksLikeDegrees => "angle_looks_like_degrees",
            WarningCode::RearLegLoadedAtEnd => "rear_leg_loaded_at_end",
            WarningCode::PaperGravityForSubject => "paper_gravity_for_subject",
            WarningCode::MassLooksLikeGrams => "mass_looks_like_grams",
            WarningCode::SpeedLooksLikeKmPerHour => "speed_looks_like_km_per_hour",
            WarningCode::OptimumOnConstraintEdge => "optimum_on_constraint_edge",
            WarningCode::OptimumOnBound => "optimum_on_bound",
            WarningCode::ObjectiveFlat => "objective_flat",
            WarningCode::StartsDisagree => "starts_disagree",
            WarningCode::NoPeriodicGaitForTrace => "no_periodic_gait_for_trace",
        }
    }

    /// When it is given, for documentation.
    pub const fn description(self) -> &'static str {
        match self {
            WarningCode::FrontForceForPaperBody => {
                "`front_force_end` is the paper's 720.4126 N (1.0292 body weights of its 70 kg at 10 m/s^2) while the mass or gravity differ; the sentence gives what `\"constant_height\"` and the same body-weight multiple would give"
            }
            WarningCode::StartRateForPaperGeometry => {
                "`theta_dot_rear_start` is the paper's -1.0854 rad/s (1.2 m/s at its 1 m hip height and -π/10 start angle) while the hip height or the start angle differ; the sentence gives the speed it makes and suggests `speed_start`"
            }
            WarningCode::AngleLooksLikeDegrees => {
                "A leg angle of 1 rad (57.3°) or more from the vertical, more than a walking leg leans: angles are in radians"
            }
            WarningCode::RearLegLoadedAtEnd => {
                "The DSP ends with the rear leg's normal force above 5 % of the body's weight: the front force does not take the body over"
            }
            WarningCode::PaperGravityForSubject => {
                "`gravity` is the paper's 10 m/s^2 (left out, or given as 10) while the mass or the hip height differ from its 70 kg and 1 m: a subject of one's own walks under 9.81 m/s^2 on Earth"
            }
            WarningCode::MassLooksLikeGrams => {
                "A mass of 1000 kg or more, more than any walking subject: masses are in kg; the sentence gives the value read as grams"
            }
            WarningCode::SpeedLooksLikeKmPerHour => {
                "A speed above 2.5 m/s (faster than people walk) that read as km/h is a walking speed (at most 9): speeds are in m/s; the sentence gives the value divided by 3.6"
            }
            WarningCode::OptimumOnConstraintEdge => {
                "The optimum lies on the edge of a constraint (its margin at most 1e-6 of its scale), not at an interior optimum of the objective: the sentence names it, with the objective's slope there and which side meets the constraints"
            }
            WarningCode::OptimumOnBound => {
                "The optimum lies on a bound of an input (within 1e-9 of its box): the objective would go on improving past it; the sentence gives the slope there"
            }
            WarningCode::ObjectiveFlat => {
                "The objective changes by at most 1e-6 of its scale over every point tried that meets the constraints: the optimum is not defined by it"
            }
            WarningCode::StartsDisagree => {
                "The starts that meet every constraint end more than 1e-3 of an input's box apart, or their objectives more than 1e-6 of its scale apart: a local optimum is likely"
            }
            WarningCode::NoPeriodicGaitForTrace => {
                "`/fit` with `speed_mean`: the subject's periodic gait at that speed, the fit's step length and the measured DSP share of a step (`periodic_gait`) could not be found, and is left out; the sentence gives the subject and why"
            }
        }
    }
}

/// One warning.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// What it is about.
    pub code: WarningCode,
    /// The input it is about, if one.
    pub parameter: Option<Parameter>,
    /// What is probably wrong and what to give instead, in a sentence.
    pub message: String,
}

/// Warnings about the inputs alone: `input` as given, `params` as validated from it.
pub fn of_inputs(input: &ParamsInput, params: &Params) -> Vec<Warning> {
    let mut warnings = Vec::new();
    let paper = |p: Parameter| p.paper_value().expect("the paper gives it");
    let paper_weight = paper(Parameter::Mass) * paper(Parameter::Gravity);
    let paper_force = paper(Parameter::FrontForceEnd);
    let other_body =
        input.mass != paper(Parameter::Mass) || input.gravity != paper(Parameter::Gravity);
    if input.front_force_end == FrontForceEnd::Newtons(paper_force) && other_body {
        let multiple = paper_force / paper_weight;
        let weight = params.weight();
        warnings.push(Warning {
            code: WarningCode::FrontForceForPaperBody,
            parameter: Some(Parameter::FrontForceEnd),
            message: format!(
                "front_force_end is the paper's {} N, which is {} body weights of its {} kg at \
                 g = {} m/s^2; this body is {} kg at g = {} m/s^2 ({} N). For this body \
                 \"constant_height\" gives {} N (m g / cos theta_front_end), and the paper's \
                 multiple, {{\"body_weights\": {}}}, gives {} N",
                number(paper_force),
                figure(multiple),
                number(paper(Parameter::Mass)),
                number(paper(Parameter::Gravity)),
                number(input.mass),
                number(input.gravity),
                figure(weight),
                figure(weight / params.theta_front_end().cos()),
                figure(multiple),
                figure(multiple * weight),
            ),
        });
    }
    let paper_rate = paper(Parameter::ThetaDotRearStart);
    let paper_height = paper(Parameter::HipHeight);
    let paper_angle = paper(Parameter::ThetaRearStart);
    let other_geometry = input.hip_height != paper_height || input.theta_rear_start != paper_angle;
    if input.theta_dot_rear_start == Some(paper_rate) && other_geometry {
        let paper_speed = paper_rate.abs() * paper_height / paper_angle.cos().powi(2);
        warnings.push(Warning {
            code: WarningCode::StartRateForPaperGeometry,
            parameter: Some(Parameter::ThetaDotRearStart),
            message: format!(
                "theta_dot_rear_start is the paper's {} rad/s, a start speed of {} m/s only at its \
                 hip_height {} m and theta_rear_start {} rad; here it makes {} m/s. To keep the \
                 paper's speed, give speed_start: {} instead of theta_dot_rear_start",
                number(paper_rate),
                figure(paper_speed),
                number(paper_height),
                figure(paper_angle),
                figure(params.speed_start()),
                figure(paper_speed),
            ),
        });
    }
    for (parameter, value) in [
        (Parameter::ThetaRearStart, input.theta_rear_start),
        (Parameter::ThetaFrontEnd, input.theta_front_end),
    ] {
        if value.abs() >= DEGREES_LIKE_ANGLE {
            let paper_angle = paper(parameter);
            warnings.push(Warning {
                code: WarningCode::AngleLooksLikeDegrees,
                parameter: Some(parameter),
                message: format!(
                    "{} = {} rad is {}° from the vertical, more than a walking leg leans (the \
                     paper's is {} rad, {}°); angles are in radians: if {}° was meant, give {}",
                    parameter.name(),
                    number(value),
                    figure(value.to_degrees()),
                    figure(paper_angle),
                    figure(paper_angle.to_degrees()),
                    number(value),
                    figure(value.to_radians()),
                ),
            });
        }
    }
    let paper_gravity = paper(Parameter::Gravity);
    if input.gravity == paper_gravity
        && (input.mass != paper(Parameter::Mass) || input.hip_height != paper_height)
    {
        warnings.push(Warning {
            code: WarningCode::PaperGravityForSubject,
            parameter: Some(Parameter::Gravity),
            message: format!(
                "gravity is the paper's {} m/s^2 (its default) while this body is not the \
                 paper's ({} kg, hip_height {} m; the paper's {} kg, {} m): for a subject on \
                 Earth give gravity: 9.81; if {} m/s^2 is meant, this warning can be ignored",
                number(paper_gravity),
                number(input.mass),
                number(input.hip_height),
                number(paper(Parameter::Mass)),
                number(paper_height),
                number(paper_gravity),
            ),
        });
    }
    let mut plausible = |parameter: Parameter, warning: Option<Warning>| {
        if let Some(w) = warning {
            warnings.push(Warning {
                parameter: Some(parameter),
                ..w
            });
        }
    };
    plausible(
        Parameter::Mass,
        mass_looks_like_grams(Parameter::Mass.name(), input.mass),
    );
    if let Some(speed) = input.speed_start {
        plausible(
            Parameter::SpeedStart,
            speed_looks_like_km_per_hour(Parameter::SpeedStart.name(), speed),
        );
    }
    warnings
}

/// The warning about a mass of [`GRAMS_LIKE_MASS`] kg or more, named `name`: what it is read as
/// grams. `parameter` is left empty, for the caller to fill.
pub fn mass_looks_like_grams(name: &str, mass: f64) -> Option<Warning> {
    (mass >= GRAMS_LIKE_MASS).then(|| Warning {
        code: WarningCode::MassLooksLikeGrams,
        parameter: None,
        message: format!(
            "{name} = {} kg is more than any walking subject ({} kg or more); masses are in kg: \
             if it is in grams, {} kg was probably meant: give {}",
            number(mass),
            number(GRAMS_LIKE_MASS),
            figure(mass / 1000.0),
            figure(mass / 1000.0),
        ),
    })
}

/// The warning about a speed above [`WALKING_SPEED_MAX`] that is a walking speed read as km/h
/// (at most [`WALKING_SPEED_MAX`] once divided by 3.6), named `name`. `parameter` is left empty,
/// for the caller to fill.
pub fn speed_looks_like_km_per_hour(name: &str, speed: f64) -> Option<Warning> {
    let per_second = speed / 3.6;
    (speed > WALKING_SPEED_MAX && per_second <= WALKING_SPEED_MAX).then(|| Warning {
        code: WarningCode::SpeedLooksLikeKmPerHour,
        parameter: None,
        message: format!(
            "{name} = {} m/s is faster than people walk (above {} m/s); speeds are in m/s: if it \
             is in km/h, {} m/s was probably meant: give {}",
            number(speed),
            number(WALKING_SPEED_MAX),
            figure(per_second),
            figure(per_second),
        ),
    })
}

/// Warnings about a solution (its own validated inputs are `solution.params`).
pub fn of_solution(solution: &Solution) -> Vec<Warning> {
    let mut warnings = Vec::new();
    let p = &solution.params;
    let s = &solution.summary;
    let normal_end = s.force_rear_end * s.theta_rear_end.cos();
    let share = normal_end / p.weight();
    if share > REAR_LOAD_SHARE_AT_END {
        warnings.push(Warning {
            code: WarningCode::RearLegLoadedAtEnd,
            parameter: None,
            message: format!(
                "the DSP ends with the rear leg still carrying {} N, {} % of the body's weight \
                 (more than {} %): the front leg's {} N at the end does not take the body over, \
                 so the hand-over to single support is not smooth; \"constant_height\" ({} N \
                 here) unloads the rear leg to zero at the end",
                figure(normal_end),
                figure(100.0 * share),
                number(100.0 * REAR_LOAD_SHARE_AT_END),
                figure(p.front_force_end()),
                figure(p.weight() / p.theta_front_end().cos()),
            ),
        });
    }
    warnings
}

/// The warnings of one solve: about its inputs, then about its solution when there is one.
pub fn of_solve(input: &ParamsInput, params: &Params, solution: Option<&Solution>) -> Vec<Warning> {
    let mut warnings = of_inputs(input, params);
    if let Some(solution) = solution {
        warnings.extend(of_solution(solution));
    }
    warnings
}

/// Warnings about an optimisation's answer found under every constraint, from its
/// [`Diagnosis`]: on a constraint's edge, on a bound, a flat objective, starts that disagree
/// (none for an infeasible answer, which says why itself).
pub fn of_optimum(optimum: &Optimum, objective: Output) -> Vec<Warning> {
    let mut warnings = Vec::new();
    if optimum.outcome != Outcome::Optimal {
        return warnings;
    }
    let d: &Diagnosis = &optimum.diagnosis;
    let unit = |u: &str| {
        if u.is_empty() {
            "1".to_string()
        } else {
            u.to_string()
        }
    };
    let objective_unit = unit(objective.unit());
    let slopes =
        |probes: &[&Probe]| {
            probes
            .iter()
            .map(|p| {
                let input_unit = unit(p.parameter.range().unit);
                let slope = p.slope.map_or("unknown (no DSP on either side)".into(), |v| {
                    format!("{} {objective_unit}/{input_unit}", figure(v))
                });
                let curvature = p.curvature.map_or(String::new(), |c| {
                    format!(", curvature {} {objective_unit}/{input_unit}^2", figure(c))
                });
                let side = |f: Option<bool>, bound: Side| match f {
                    Some(true) => "meets every constraint",
                    Some(false) => "misses a constraint",
                    None if p.at_bound == Some(bound) => "is outside the box",
                    None => "has no DSP",
                };
                format!(
                    "d {}/d {} = {slope}{curvature} (a step of {} {input_unit} below {}, above {})",
                    objective.name(),
                    p.parameter.name(),
                    figure(p.step),
                    side(p.below_feasible, Side::Low),
                    side(p.above_feasible, Side::High),
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
        };
    let all: Vec<&Probe> = d.probes.iter().collect();
    let at = optimum
        .inputs
        .iter()
        .map(|(p, x)| format!("{} = {} {}", p.name(), figure(*x), unit(p.range().unit)))
        .collect::<Vec<_>>()
        .join(", ");
    if d.place == crate::studies::optimize::Place::Flat {
        warnings.push(Warning {
            code: WarningCode::ObjectiveFlat,
            parameter: None,
            message: format!(
                "{} changes by {} {objective_unit} over every point tried that meets the \
                 constraints, at most {} of its scale ({} {objective_unit}): it is flat, and the \
                 optimum at {at} is one point among many as good",
                objective.name(),
                figure(d.objective_range),
                number(crate::studies::optimize::FLAT_OBJECTIVE),
                figure(d.objective_scale),
            ),
        });
    }
    if !d.active.is_empty() {
        let names = d
            .active
            .iter()
            .map(|a| format!("{} (margin {})", a.name, figure(a.margin)))
            .collect::<Vec<_>>()
            .join(", ");
        warnings.push(Warning {
            code: WarningCode::OptimumOnConstraintEdge,
            parameter: None,
            message: format!(
                "the optimum at {at} lies on the edge of {names}, not at an interior optimum \
                 of {}: it is where the constraint stops the objective, so it moves with the \
                 constraint; measured there: {}",
                objective.name(),
                slopes(&all),
            ),
        });
    }
    let on_bound: Vec<&Probe> = d.probes.iter().filter(|p| p.at_bound.is_some()).collect();
    if !on_bound.is_empty() {
        let bounds = on_bound
            .iter()
            .map(|p| {
                let side = match p.at_bound {
                    Some(Side::Low) => "low",
                    _ => "high",
                };
                format!("{}'s {side} bound", p.parameter.name())
            })
            .collect::<Vec<_>>()
            .join(", ");
        warnings.push(Warning {
            code: WarningCode::OptimumOnBound,
            parameter: None,
            message: format!(
                "the optimum at {at} lies on {bounds}: {} may go on improving past it (widen the \
                 bound to see); measured there: {}",
                objective.name(),
                slopes(&on_bound),
            ),
        });
    }
    let st = &d.starts;
    if !st.agree {
        warnings.push(Warning {
            code: WarningCode::StartsDisagree,
            parameter: None,
            message: format!(
                "the {} of {} starts that meet every constraint end apart: by up to {} of an \
                 input's box and {} {objective_unit} in {} (more than {} of the box or {} of the \
                 objective's scale, {} {objective_unit}); a local optimum is likely: add starts",
                st.feasible,
                st.total,
                figure(st.inputs),
                figure(st.objective),
                objective.name(),
                number(crate::studies::optimize::STARTS_SPREAD),
                number(crate::studies::optimize::FLAT_OBJECTIVE),
                figure(d.objective_scale),
            ),
        });
    }
    warnings
}

/// A derived figure to five significant digits, without trailing zeros: `893.74`, `1.0292`,
/// `19.468`, `-0.31416`.
pub fn figure(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return number(v);
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-4..15).contains(&magnitude) {
        return format!("{v:.4e}");
    }
    let decimals = (4 - magnitude).max(0) as usize;
    let text = format!("{v:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    if text == "-0" { "0".into() } else { text }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Deadline, Numerics, paper_input};
    use crate::solution::{SolveOptions, solve};
    use crate::studies::optimize::{Constraint, Goal, Problem, Variable, optimize};
    use crate::studies::study::STUDY_OPTIONS;

    fn solved(input: &ParamsInput) -> (Params, Solution) {
        let params = Params::parse(input).unwrap();
        let options = SolveOptions {
            samples: 2,
            epsilon_curve: 0,
        };
        let solution = solve(&params, &Numerics::default(), options, Deadline::default()).unwrap();
        (params, solution)
    }

    fn codes(warnings: &[Warning]) -> Vec<&'static str> {
        warnings.iter().map(|w| w.code.code()).collect()
    }

    #[test]
    fn the_papers_case_has_no_warning() {
        let input = paper_input();
        let (params, solution) = solved(&input);
        assert_eq!(of_solve(&input, &params, Some(&solution)), []);
    }

    #[test]
    fn a_heavier_subject_with_the_papers_force_and_rate_is_told_what_to_give_instead() {
        let mut input = paper_input();
        input.mass = 85.0;
        input.hip_height = 0.95;
        let (params, solution) = solved(&input);
        let warnings = of_solve(&input, &params, Some(&solution));
        assert_eq!(
            codes(&warnings),
            [
                "front_force_end_for_paper_body",
                "theta_dot_for_paper_geometry",
                "paper_gravity_for_subject",
                "rear_leg_loaded_at_end"
            ]
        );
        assert_eq!(
            warnings[0].message,
            "front_force_end is the paper's 720.4126 N, which is 1.0292 body weights of its 70 kg \
             at g = 10 m/s^2; this body is 85 kg at g = 10 m/s^2 (850 N). For this body \
             \"constant_height\" gives 893.74 N (m g / cos theta_front_end), and the paper's \
             multiple, {\"body_weights\": 1.0292}, gives 874.79 N"
        );
        assert!(
            warnings[1].message.contains("here it makes 1.14 m/s")
                && warnings[1].message.contains("give speed_start: 1.2"),
            "{}",
            warnings[1].message
        );
        assert_eq!(
            warnings[2].message,
            "gravity is the paper's 10 m/s^2 (its default) while this body is not the paper's \
             (85 kg, hip_height 0.95 m; the paper's 70 kg, 1 m): for a subject on Earth give \
             gravity: 9.81; if 10 m/s^2 is meant, this warning can be ignored"
        );
        assert_eq!(warnings[2].parameter, Some(Parameter::Gravity));
        assert!(
            warnings[3].message.starts_with(
                "the DSP ends with the rear leg still carrying 164.85 N, 19.394 % of the body's weight"
            ),
            "{}",
            warnings[3].message
        );
    }

    #[test]
    fn the_warned_about_alternatives_clear_the_warnings() {
        let mut input = paper_input();
        input.mass = 85.0;
        input.hip_height = 0.95;
        input.theta_dot_rear_start = None;
        input.speed_start = Some(1.2);
        input.front_force_end = FrontForceEnd::ConstantHeight;
        let (params, solution) = solved(&input);
        assert_eq!(
            codes(&of_solve(&input, &params, Some(&solution))),
            ["paper_gravity_for_subject"]
        );
        input.gravity = 9.81;
        let (params, solution) = solved(&input);
        assert_eq!(of_solve(&input, &params, Some(&solution)), []);
        // The paper's multiple of body weight takes the rear leg to its paper share, 2.1 %.
        input.front_force_end = FrontForceEnd::BodyWeights(720.4126 / 700.0);
        let (params, solution) = solved(&input);
        assert_eq!(of_solve(&input, &params, Some(&solution)), []);
    }

    #[test]
    fn an_angle_of_a_radian_or_more_looks_like_degrees() {
        let mut input = paper_input();
        input.theta_front_end = 1.0;
        let params = Params::parse(&input).unwrap();
        let warnings = of_inputs(&input, &params);
        assert_eq!(codes(&warnings), ["angle_looks_like_degrees"]);
        assert_eq!(warnings[0].parameter, Some(Parameter::ThetaFrontEnd));
        assert_eq!(
            warnings[0].message,
            "theta_front_end = 1 rad is 57.296° from the vertical, more than a walking leg leans \
             (the paper's is 0.31416 rad, 18°); angles are in radians: if 1° was meant, give 0.017453"
        );
        input.theta_front_end = 0.99;
        let params = Params::parse(&input).unwrap();
        assert_eq!(of_inputs(&input, &params), []);
    }

    #[test]
    fn the_papers_gravity_is_warned_about_for_another_mass_or_hip_height_alone() {
        let mut input = paper_input();
        for (mass, hip_height, gravity, warned) in [
            (70.0, 1.0, 10.0, false),
            (70.0, 1.0, 9.81, false),
            (82.0, 1.0, 10.0, true),
            (70.0, 0.95, 10.0, true),
            (82.0, 0.95, 9.81, false),
            (70.0, 0.95, 9.81, false),
        ] {
            input.mass = mass;
            input.hip_height = hip_height;
            input.gravity = gravity;
            let params = Params::parse(&input).unwrap();
            let found = of_inputs(&input, &params);
            let gravity_warned = codes(&found).contains(&"paper_gravity_for_subject");
            assert_eq!(
                gravity_warned, warned,
                "{mass} kg, {hip_height} m, {gravity}"
            );
        }
    }

    #[test]
    fn a_mass_of_a_tonne_or_more_looks_like_grams() {
        let mut input = paper_input();
        input.mass = 82_000.0;
        input.gravity = 9.81;
        input.front_force_end = FrontForceEnd::ConstantHeight;
        let params = Params::parse(&input).unwrap();
        let warnings = of_inputs(&input, &params);
        assert_eq!(codes(&warnings), ["mass_looks_like_grams"]);
        assert_eq!(warnings[0].parameter, Some(Parameter::Mass));
        assert_eq!(
            warnings[0].message,
            "mass = 82000 kg is more than any walking subject (1000 kg or more); masses are in \
             kg: if it is in grams, 82 kg was probably meant: give 82"
        );
        for (mass, warned) in [(999.99, false), (1000.0, true), (100_000.0, true)] {
            assert_eq!(
                mass_looks_like_grams("mass", mass).is_some(),
                warned,
                "{mass}"
            );
        }
        assert_eq!(mass_looks_like_grams("mass", 999.0), None);
    }

    #[test]
    fn a_speed_that_is_a_walking_speed_in_km_per_hour_looks_like_it() {
        let mut input = paper_input();
        input.theta_dot_rear_start = None;
        input.speed_start = Some(5.0);
        let params = Params::parse(&input).unwrap();
        let warnings = of_inputs(&input, &params);
        assert_eq!(codes(&warnings), ["speed_looks_like_km_per_hour"]);
        assert_eq!(warnings[0].parameter, Some(Parameter::SpeedStart));
        assert_eq!(
            warnings[0].message,
            "speed_start = 5 m/s is faster than people walk (above 2.5 m/s); speeds are in m/s: \
             if it is in km/h, 1.3889 m/s was probably meant: give 1.3889"
        );
        // Above 2.5 m/s and at most 9 (2.5 m/s read as km/h); 2.5 itself is a walking speed.
        for (speed, warned) in [
            (1.4, false),
            (2.5, false),
            (2.5000001, true),
            (9.0, true),
            (9.0000001, false),
            (20.0, false),
        ] {
            let w = speed_looks_like_km_per_hour("speed_mean", speed);
            assert_eq!(w.is_some(), warned, "{speed}");
            if let Some(w) = w {
                assert!(w.message.starts_with("speed_mean = "), "{}", w.message);
                assert_eq!(w.parameter, None);
                let meant: f64 = w.message.rsplit("give ").next().unwrap().parse().unwrap();
                assert!((meant - speed / 3.6).abs() <= 5e-5 * speed, "{meant}");
            }
        }
    }

    fn optimum(
        objective: Output,
        low: f64,
        constraints: &[Constraint],
        base: ParamsInput,
    ) -> Optimum {
        let p = Problem::parse(
            &base,
            Goal::Minimize,
            objective,
            &[Variable {
                parameter: Parameter::FootSeparation,
                low,
                high: 0.9,
            }],
            constraints,
            4,
            2000,
            1e-8,
        )
        .unwrap();
        optimize(&p, &Numerics::default(), STUDY_OPTIONS, Deadline::default()).unwrap()
    }

    #[test]
    fn an_optimum_on_a_constraints_edge_or_a_bound_is_named_with_its_slope() {
        // The subject of issue 24: its least positive work is on the unilateral edge.
        let mut base = paper_input();
        base.mass = 82.0;
        base.hip_height = 0.95;
        base.gravity = 9.81;
        base.front_force_end = FrontForceEnd::ConstantHeight;
        base.theta_dot_rear_start = None;
        base.speed_start = Some(1.4);
        let o = optimum(
            Output::WorkTotalPositive,
            0.6,
            &[Constraint::Feasible],
            base,
        );
        let warnings = of_optimum(&o, Output::WorkTotalPositive);
        assert_eq!(codes(&warnings), ["optimum_on_constraint_edge"]);
        let slope = o.diagnosis.probes[0].slope.unwrap();
        assert!(
            warnings[0].message.starts_with(&format!(
                "the optimum at foot_separation = {} m lies on the edge of unilateral",
                figure(o.inputs[0].1)
            )) && warnings[0].message.contains(&format!(
                "d work_total_positive/d foot_separation = {} J/m",
                figure(slope)
            )) && warnings[0]
                .message
                .contains("below has no DSP, above meets every constraint"),
            "{}",
            warnings[0].message
        );
        // Work per metre is least at the shortest step: the low bound.
        let o = optimum(Output::WorkTotalPositivePerMetre, 0.7, &[], paper_input());
        let warnings = of_optimum(&o, Output::WorkTotalPositivePerMetre);
        assert_eq!(codes(&warnings), ["optimum_on_bound"]);
        assert!(
            warnings[0]
                .message
                .contains("lies on foot_separation's low bound")
                && warnings[0].message.contains("below is outside the box"),
            "{}",
            warnings[0].message
        );
    }

    #[test]
    fn every_code_is_distinct_and_snake_case() {
        let mut seen = std::collections::BTreeSet::new();
        for code in WarningCode::ALL {
            assert!(seen.insert(code.code()));
            assert!(
                code.code()
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c == '_')
            );
            assert!(!code.description().is_empty());
        }
    }

    #[test]
    fn figures_have_five_significant_digits_and_no_trailing_zeros() {
        assert_eq!(figure(893.7438), "893.74");
        assert_eq!(figure(1.029160857), "1.0292");
        assert_eq!(figure(850.0), "850");
        assert_eq!(figure(-0.3141592653589793), "-0.31416");
        assert_eq!(figure(12345678.0), "12345678");
        assert_eq!(figure(0.0), "0");
        assert_eq!(figure(1.2e-7), "1.2000e-7");
    }
}
