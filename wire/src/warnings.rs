//! The wire form of the solver's warnings (`double_support_solver::warnings`, where they are
//! decided: a pure function of the inputs and the solution, so that every front end on the solver
//! crate gives the same ones). Every answer carries a `warnings` list, empty when there is none;
//! a sweep's list gathers its points' warnings, each with the points it applies to.

use serde::Serialize;

use double_support_solver::warnings::{self as solver_warnings, WarningCode as Code};

/// What a warning is about: a stable code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum WarningCode {
    /// `front_force_end` is the paper's 720.4126 N while the mass or gravity differ from its
    /// 70 kg and 10 m/s^2.
    FrontForceEndForPaperBody,
    /// `theta_dot_rear_start` is the paper's -1.0854 rad/s while the hip height or the start
    /// angle differ: the start speed is not the paper's 1.2 m/s.
    ThetaDotForPaperGeometry,
    /// A leg angle of 1 rad (57.3°) or more: angles are in radians.
    AngleLooksLikeDegrees,
    /// The DSP ends with the rear leg's normal force above 5 % of the body's weight.
    RearLegLoadedAtEnd,
    /// `gravity` is the paper's 10 m/s^2 while the mass or the hip height differ from its 70 kg
    /// and 1 m: for a subject on Earth, 9.81.
    PaperGravityForSubject,
    /// A mass of 1000 kg or more: masses are in kg, and the value read as grams is given.
    MassLooksLikeGrams,
    /// A speed above 2.5 m/s that is a walking speed read as km/h (at most 9): speeds are in
    /// m/s, and the value divided by 3.6 is given.
    SpeedLooksLikeKmPerHour,
    /// `/optimize`: the optimum lies on the edge of a constraint, not at an interior optimum
    /// (`diagnosis.active_constraints`).
    OptimumOnConstraintEdge,
    /// `/optimize`: the optimum lies on a bound of an input.
    OptimumOnBound,
    /// `/optimize`: the objective is flat over the feasible points tried.
    ObjectiveFlat,
    /// `/optimize`: the feasible starts end apart (`diagnosis.starts`).
    StartsDisagree,
    /// `/fit` with `speed_mean`: the subject has no periodic gait at that speed, the fit's step
    /// length and the measured DSP share of a step; `periodic_gait` is left out.
    NoPeriodicGaitForTrace,
}

impl WarningCode {
    /// Its name on every wire (JSON, CSV, the command line): the solver's `code()`.
    pub const fn name(self) -> &'static str {
        match self {
            WarningCode::FrontForceEndForPaperBody => Code::FrontForceForPaperBody.code(),
            WarningCode::ThetaDotForPaperGeometry => Code::StartRateForPaperGeometry.code(),
            WarningCode::AngleLooksLikeDegrees => Code::AngleLooksLikeDegrees.code(),
            WarningCode::RearLegLoadedAtEnd => Code::RearLegLoadedAtEnd.code(),
            WarningCode::PaperGravityForSubject => Code::PaperGravityForSubject.code(),
            WarningCode::MassLooksLikeGrams => Code::MassLooksLikeGrams.code(),
            WarningCode::SpeedLooksLikeKmPerHour => Code::SpeedLooksLikeKmPerHour.code(),
            WarningCode::OptimumOnConstraintEdge => Code::OptimumOnConstraintEdge.code(),
            WarningCode::OptimumOnBound => Code::OptimumOnBound.code(),
            WarningCode::ObjectiveFlat => Code::ObjectiveFlat.code(),
            WarningCode::StartsDisagree => Code::StartsDisagree.code(),
            WarningCode::NoPeriodicGaitForTrace => Code::NoPeriodicGaitForTrace.code(),
        }
    }
}

impl From<Code> for WarningCode {
    fn from(code: Code) -> Self {
        match code {
            Code::FrontForceForPaperBody => WarningCode::FrontForceEndForPaperBody,
            Code::StartRateForPaperGeometry => WarningCode::ThetaDotForPaperGeometry,
            Code::AngleLooksLikeDegrees => WarningCode::AngleLooksLikeDegrees,
            Code::RearLegLoadedAtEnd => WarningCode::RearLegLoadedAtEnd,
            Code::PaperGravityForSubject => WarningCode::PaperGravityForSubject,
            Code::MassLooksLikeGrams => WarningCode::MassLooksLikeGrams,
            Code::SpeedLooksLikeKmPerHour => WarningCode::SpeedLooksLikeKmPerHour,
            Code::OptimumOnConstraintEdge => WarningCode::OptimumOnConstraintEdge,
            Code::OptimumOnBound => WarningCode::OptimumOnBound,
            Code::ObjectiveFlat => WarningCode::ObjectiveFlat,
            Code::StartsDisagree => WarningCode::StartsDisagree,
            Code::NoPeriodicGaitForTrace => WarningCode::NoPeriodicGaitForTrace,
        }
    }
}

/// A valid input that is probably not what was meant, or a result that says so.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Warning {
    /// Stable: a client may act on it.
    pub code: WarningCode,
    /// The input it is about, e.g. `params.front_force_end`, if one.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub field: Option<String>,
    /// What is probably wrong and what to give instead, in a sentence (for a sweep, that of the
    /// first point in `points`).
    pub message: String,
    /// In a sweep's list: the points (indices into `points`) it applies to.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub points: Option<Vec<usize>>,
}

impl From<&solver_warnings::Warning> for Warning {
    fn from(w: &solver_warnings::Warning) -> Self {
        Warning {
            code: w.code.into(),
            field: w.parameter.map(|p| format!("params.{}", p.name())),
            message: w.message.clone(),
            points: None,
        }
    }
}

impl Warning {
    /// A warning the solver gives about a quantity outside the DSP's inputs (its `parameter`
    /// empty), at the request's `field`.
    pub fn at(w: &solver_warnings::Warning, field: impl Into<String>) -> Self {
        Warning {
            field: Some(field.into()),
            ..Warning::from(w)
        }
    }
}

/// The wire form of a list of warnings.
pub fn of(warnings: &[solver_warnings::Warning]) -> Vec<Warning> {
    warnings.iter().map(Warning::from).collect()
}

/// A sweep's warnings: one per code and field over all points, in the order first met, each
/// with the message of its first point and every point it applies to.
pub fn gathered<'a>(
    per_point: impl IntoIterator<Item = &'a [solver_warnings::Warning]>,
) -> Vec<Warning> {
    let mut gathered: Vec<Warning> = Vec::new();
    for (i, warnings) in per_point.into_iter().enumerate() {
        for w in warnings {
            let w = Warning::from(w);
            match gathered
                .iter_mut()
                .find(|g| g.code == w.code && g.field == w.field)
            {
                Some(g) => g.points.get_or_insert_with(Vec::new).push(i),
                None => gathered.push(Warning {
                    points: Some(vec![i]),
                    ..w
                }),
            }
        }
    }
    gathered
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wire_codes_are_the_solvers() {
        for code in Code::ALL {
            let wire = WarningCode::from(code);
            assert_eq!(serde_json::to_value(wire).unwrap(), code.code());
            assert_eq!(wire.name(), code.code());
        }
    }

    #[test]
    fn a_sweeps_warnings_are_gathered_by_code_and_field_with_their_points() {
        let w = |code, message: &str| solver_warnings::Warning {
            code,
            parameter: None,
            message: message.into(),
        };
        let points = [
            vec![],
            vec![w(Code::RearLegLoadedAtEnd, "first")],
            vec![
                w(Code::AngleLooksLikeDegrees, "angle"),
                w(Code::RearLegLoadedAtEnd, "second"),
            ],
        ];
        let gathered = gathered(points.iter().map(Vec::as_slice));
        assert_eq!(gathered.len(), 2);
        assert_eq!(gathered[0].message, "first");
        assert_eq!(gathered[0].points, Some(vec![1, 2]));
        assert_eq!(gathered[1].code, WarningCode::AngleLooksLikeDegrees);
        assert_eq!(gathered[1].points, Some(vec![2]));
    }
}
