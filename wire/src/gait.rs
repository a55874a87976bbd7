//! `POST /gait`: the whole step of docs/model.md §9 (the DSP with the constant-height front force,
//! then the linear-inverted-pendulum single support to the next touchdown), in four forms:
//!
//! - **one step**: `{"params": {...}}`;
//! - **a periodic gait**: `{"params": {...}, "periodic": {"solve_for": ..., targets}}`, the given
//!   values of the unknowns as the first guess; the stride (two steps, the legs relabelled);
//! - **a subject's gait**: `{"subject": {mass, hip_height or leg_length, speed_mean,
//!   foot_separation}}`, the periodic gait at that speed and step length with the DSP fraction of
//!   human walking unless given, every input echoed with its origin;
//! - **a sweep of gaits** (`"vary"`): one of the classic curves of walking energetics.
//!
//! The request and answer types, `from_request` (the solver's typed problems rendered at their
//! request fields), `run`, and the CSV and Arrow forms: the step's trajectory, the stride or the
//! sweep's points.

use serde::{Deserialize, Serialize};

use super::inputs::{self, Force, Numerics, Params};
use super::solution::{self, Constraints as DspConstraints, Work, WorkSplit};
use super::units::{self, Units};
use super::warnings::{self, Warning};
use super::{ApiError, Cost, Endpoint, Meta, hash_of};
use crate::error::Errors;
use double_support_solver::gait::{
    self as gait, ClassicCurve, GaitError, GaitField, InvalidGait, NewtonMethod, Origin,
    PeriodicProblem, Stature, StepOptions, StepParams, SubjectField, SubjectInput, TargetKind,
    Variable,
};
use double_support_solver::limits::{Count, Total};
use double_support_solver::params::{FrontForceEnd, ParamsInput};
use double_support_solver::warnings as solver_warnings;
use double_support_solver::{self as solver, Deadline};

/// An input of a step that a periodic gait can solve for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
#[serde(remote = "Self")]
pub enum GaitVariable {
    /// `V_i`, m/s.
    SpeedStart,
    /// `θ_Ri`, rad.
    ThetaRearStart,
    /// `θ_Ff`, rad.
    ThetaFrontEnd,
    /// `L`, m.
    FootSeparation,
    /// `y0`, m.
    HipHeight,
}

string_enum!(GaitVariable);

impl GaitVariable {
    fn solver(self) -> Variable {
        match self {
            GaitVariable::SpeedStart => Variable::SpeedStart,
            GaitVariable::ThetaRearStart => Variable::ThetaRearStart,
            GaitVariable::ThetaFrontEnd => Variable::ThetaFrontEnd,
            GaitVariable::FootSeparation => Variable::FootSeparation,
            GaitVariable::HipHeight => Variable::HipHeight,
        }
    }

    fn of(v: Variable) -> GaitVariable {
        match v {
            Variable::SpeedStart => GaitVariable::SpeedStart,
            Variable::ThetaRearStart => GaitVariable::ThetaRearStart,
            Variable::ThetaFrontEnd => GaitVariable::ThetaFrontEnd,
            Variable::FootSeparation => GaitVariable::FootSeparation,
            Variable::HipHeight => GaitVariable::HipHeight,
        }
    }
}

/// The unknowns of a periodic gait: one input's name, or a list of them.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum SolveFor {
    /// One unknown.
    One(GaitVariable),
    /// Several.
    Many(Vec<GaitVariable>),
}

impl SolveFor {
    fn list(&self) -> Vec<GaitVariable> {
        match self {
            SolveFor::One(v) => vec![*v],
            SolveFor::Many(v) => v.clone(),
        }
    }
}

impl<'de> Deserialize<'de> for SolveFor {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Names;
        impl<'de> serde::de::Visitor<'de> for Names {
            type Value = SolveFor;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an input's name or a list of names")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<SolveFor, E> {
                GaitVariable::deserialize(serde::de::IntoDeserializer::<E>::into_deserializer(v))
                    .map(SolveFor::One)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<SolveFor, A::Error> {
                let mut names = Vec::new();
                while let Some(v) = seq.next_element::<GaitVariable>()? {
                    names.push(v);
                }
                Ok(SolveFor::Many(names))
            }
        }
        deserializer.deserialize_any(Names)
    }
}

/// A periodic gait: `speed_next = speed_start`, and the targets given. As many unknowns as
/// targets plus one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PeriodicSpec {
    /// The inputs to solve for (`params`' values are the first guess): `speed_start`,
    /// `theta_rear_start`, `theta_front_end`, `foot_separation`, `hip_height`.
    #[cfg_attr(feature = "openapi", schema(example = json!(["speed_start", "theta_rear_start"])))]
    pub solve_for: SolveFor,
    /// Target: the step's mean speed `foot_separation / step_duration`, m/s (> 0, < 50).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(example = 1.2))]
    pub speed_mean: Option<f64>,
    /// Target: the cadence `60 / step_duration`, steps/min (> 0, < 1000).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cadence: Option<f64>,
    /// Target: `dsp_duration / step_duration`, dimensionless (> 0, < 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dsp_fraction: Option<f64>,
}

/// A subject, as a gait lab measures one. Exactly one of `hip_height` and `leg_length`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SubjectSpec {
    /// Body mass, kg.
    #[cfg_attr(feature = "openapi", schema(example = 70.0))]
    pub mass: f64,
    /// Hip height `y0` (greater trochanter to floor when standing), m.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(example = 0.9))]
    pub hip_height: Option<f64>,
    /// Leg length `ℓ`, m: the hip height is then `sqrt(ℓ² − (foot_separation/2)²)`, two
    /// straight legs spanning the step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub leg_length: Option<f64>,
    /// Walking speed: the step's mean speed, m/s.
    #[cfg_attr(feature = "openapi", schema(example = 1.3))]
    pub speed_mean: f64,
    /// Step length (heel to heel), m.
    #[cfg_attr(feature = "openapi", schema(example = 0.7))]
    pub foot_separation: f64,
    /// `dsp_duration / step_duration` to walk with, dimensionless; default 0.2 (two double supports of about
    /// 10 % of the gait cycle each: Perry & Burnfield 2010).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(
        feature = "openapi",
        schema(exclusive_minimum = 0.0, exclusive_maximum = 1.0)
    )]
    pub dsp_fraction: Option<f64>,
    /// Gravity, m/s^2; default 9.81 (a subject walks on Earth).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity: Option<f64>,
    /// The least normal force the rear leg must keep (as `params.min_normal_force`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_normal_force: Option<Force>,
    /// The foot–ground friction coefficient, dimensionless (as `params.friction_coefficient`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_coefficient: Option<f64>,
}

impl SubjectSpec {
    /// The solver's subject at `stature` (the hip height or the leg length this spec gives):
    /// the paper's least normal force and friction coefficient where it gives none.
    pub fn input(&self, stature: Stature) -> SubjectInput {
        let base = solver::params::paper_input();
        SubjectInput {
            mass: self.mass,
            stature,
            speed_mean: self.speed_mean,
            foot_separation: self.foot_separation,
            dsp_fraction: self.dsp_fraction,
            gravity: self.gravity,
            min_normal_force: self
                .min_normal_force
                .map(Into::into)
                .unwrap_or(base.min_normal_force),
            friction_coefficient: self
                .friction_coefficient
                .unwrap_or(base.friction_coefficient),
        }
    }
}

/// A classic curve of walking energetics, each a periodic gait in `speed_start`,
/// `theta_rear_start` and `theta_front_end` at a DSP fraction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
#[serde(remote = "Self")]
pub enum GaitCurve {
    /// The step length (`values`, m) at the fixed `cadence` (Donelan, Kram & Kuo 2002).
    StepLengthAtCadence,
    /// The step length (`values`, m) at the fixed `speed_mean`.
    StepLengthAtSpeed,
    /// The mean speed (`values`, m/s) at `params.foot_separation`.
    SpeedAtStepLength,
}

string_enum!(GaitCurve);

/// A sweep of periodic gaits along a classic curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct GaitVary {
    /// Which curve.
    pub curve: GaitCurve,
    /// The step lengths (m) or speeds (m/s) along it.
    #[cfg_attr(feature = "openapi", schema(example = json!([0.5, 0.6, 0.7, 0.8])))]
    pub values: Vec<f64>,
    /// Steps per minute, for `step_length_at_cadence`.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(example = 110.0))]
    pub cadence: Option<f64>,
    /// The mean speed, m/s, for `step_length_at_speed`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_mean: Option<f64>,
    /// The DSP fraction of every gait, dimensionless; default 0.2 (as a subject's).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(
        feature = "openapi",
        schema(exclusive_minimum = 0.0, exclusive_maximum = 1.0)
    )]
    pub dsp_fraction: Option<f64>,
}

/// `POST /gait`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct GaitRequest {
    /// The step's inputs (the DSP's, `front_force_end` fixed at `constant_height`); `{}` is the
    /// paper's case. Not with `subject`.
    #[serde(
        default,
        deserialize_with = "inputs::present",
        skip_serializing_if = "Option::is_none"
    )]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub params: Option<Params>,
    /// Numerical settings of every DSP solve.
    #[serde(default)]
    pub numerics: Numerics,
    /// A periodic gait instead of one step.
    #[serde(
        default,
        deserialize_with = "inputs::present",
        skip_serializing_if = "Option::is_none"
    )]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub periodic: Option<PeriodicSpec>,
    /// A subject's gait (instead of `params` and `periodic`).
    #[serde(
        default,
        deserialize_with = "inputs::present",
        skip_serializing_if = "Option::is_none"
    )]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub subject: Option<SubjectSpec>,
    /// A sweep of periodic gaits along a classic curve, from `params` (not with `periodic` or
    /// `subject`).
    #[serde(
        default,
        deserialize_with = "inputs::present",
        skip_serializing_if = "Option::is_none"
    )]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub vary: Option<GaitVary>,
    // `Count::GaitSamples`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples_per_phase: Option<usize>,
}

/// Which form a request took.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum GaitForm {
    /// One step.
    Step,
    /// A periodic gait.
    Periodic,
    /// A subject's periodic gait.
    Subject,
    /// A sweep of periodic gaits.
    Sweep,
}

/// A phase of the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum GaitPhase {
    /// Both feet on the ground.
    DoubleSupport,
    /// The front foot alone.
    SingleSupport,
}

impl GaitPhase {
    fn of(p: gait::step::Phase) -> GaitPhase {
        match p {
            gait::step::Phase::DoubleSupport => GaitPhase::DoubleSupport,
            gait::step::Phase::SingleSupport => GaitPhase::SingleSupport,
        }
    }

    /// Its name in the answers.
    pub fn name(self) -> &'static str {
        match self {
            GaitPhase::DoubleSupport => "double_support",
            GaitPhase::SingleSupport => "single_support",
        }
    }
}

/// The step's figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct StepSummary {
    /// `t_f`, the DSP's duration, s.
    pub dsp_duration: f64,
    /// `T_SSP`, the single support's, s.
    pub ssp_duration: f64,
    /// `T_step = t_f + T_SSP`, touchdown to touchdown, s.
    pub step_duration: f64,
    /// `V_i`, m/s.
    pub speed_start: f64,
    /// `V_f`, at lift-off (the DSP's end), m/s.
    pub speed_lift_off: f64,
    /// At the next touchdown, where the next DSP starts, m/s.
    pub speed_next: f64,
    /// `speed_next − speed_start`, m/s: zero for a periodic gait.
    pub speed_mismatch: f64,
    /// The single support's least speed (at mid-stance), m/s.
    pub ssp_speed_min: f64,
    /// When the hip passes over the stance foot, s since the touchdown; absent if it does not.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub mid_stance_time: Option<f64>,
    /// The step's mean speed `foot_separation / step_duration` (the walking speed; the target
    /// `speed_mean` of a periodic gait), m/s. Not the DSP's mean speed, `dsp_speed_mean`.
    pub step_speed_mean: f64,
    /// The DSP's mean speed (what `/solve` calls `summary.speed_mean`), m/s.
    pub dsp_speed_mean: f64,
    /// The cadence `60 / step_duration`, steps/min.
    pub cadence: f64,
    /// `dsp_duration / step_duration`, dimensionless: the share of the gait cycle in double support.
    pub dsp_fraction: f64,
    /// The single support's orbital energy `V_f² − g y0 tan² θ_Ff`, m^2/s^2.
    pub orbital_energy: f64,
}

/// The legs' work over the step (individual limbs), J.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct StepWork {
    /// The DSP's, as `/solve` reports it.
    pub dsp: Work,
    /// The single support's stance (front) leg.
    pub ssp: WorkSplit,
    /// The rear (trailing) leg over the step.
    pub trailing: WorkSplit,
    /// The front (leading) leg over the step.
    pub leading: WorkSplit,
    /// Both legs: the net is `½ m (speed_next² − speed_start²)`.
    pub total: WorkSplit,
    /// `total.positive / foot_separation`, J/m.
    pub positive_per_metre: f64,
    /// The mechanical cost of transport `total.positive / (m g foot_separation)`, dimensionless.
    pub cost_of_transport: f64,
}

/// The forces along the two legs of a hand-over, just before and just after it, N.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct HandOver {
    /// When, s since the touchdown.
    pub time: f64,
    /// The force along the leg carrying the body through it, before, N.
    pub carrying_before: f64,
    /// The same leg's, after, N.
    pub carrying_after: f64,
    /// The force along the other leg (landing or lifting off), before, N.
    pub other_before: f64,
    /// The other leg's, after, N.
    pub other_after: f64,
    /// The largest jump of a leg's force across it, N: zero in the model.
    pub jump: f64,
}

/// The step's three hand-overs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct HandOvers {
    /// The front foot lands.
    pub touchdown: HandOver,
    /// The rear foot lifts off (its force is 0 by construction).
    pub lift_off: HandOver,
    /// The next foot lands.
    pub next_touchdown: HandOver,
}

/// The unilateral and friction constraints over the whole step.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct StepConstraints {
    /// Both phases hold.
    pub feasible: bool,
    /// The DSP's, as `/solve` reports them (the rear force's zero at lift-off is the model's
    /// construction, judged with the edge tolerance).
    pub dsp: DspConstraints,
    /// The single support's normal force, `m g`, N.
    pub ssp_min_normal_force: f64,
    /// It is at least `min_normal_force`.
    pub ssp_unilateral_ok: bool,
    /// The single support's largest friction ratio `|F_x| / F_y` (at an end), dimensionless.
    pub ssp_friction_ratio_max: f64,
    /// When, s since the touchdown.
    pub ssp_friction_time: f64,
    /// It is within `friction_coefficient`.
    pub ssp_friction_ok: bool,
    /// The largest friction ratio over the step, dimensionless.
    pub friction_ratio_max: f64,
    /// In words.
    pub verdict: String,
}

/// The step from touchdown to the next touchdown, column by column; the trailing foot is the
/// rear one at touchdown (it swings in single support), the leading foot the front one. Forces
/// are the ground's on the body: vertical up, fore-aft positive forward.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct StepTrajectory {
    /// Time since the touchdown, s.
    pub t: Vec<f64>,
    /// The phase (an instant at a boundary appears at the end of one phase and the start of the
    /// next).
    pub phase: Vec<GaitPhase>,
    /// The hip's position from the trailing foot, m.
    pub hip_x: Vec<f64>,
    /// The hip's horizontal speed, m/s.
    pub hip_velocity: Vec<f64>,
    /// The trailing foot's vertical force, N.
    pub vertical_trailing: Vec<f64>,
    /// Its fore-aft force, N.
    pub fore_aft_trailing: Vec<f64>,
    /// The leading foot's vertical force, N.
    pub vertical_leading: Vec<f64>,
    /// Its fore-aft force, N.
    pub fore_aft_leading: Vec<f64>,
}

/// A periodic gait's stride: two steps, the legs relabelled, from the reference foot's touchdown
/// (0 %) to its next (100 %).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct StrideTable {
    /// `100 t / (2 step_duration)`, %.
    pub percent: Vec<f64>,
    /// Time since the reference foot's touchdown, s.
    pub t: Vec<f64>,
    /// 0 while the reference foot leads, 1 while it trails.
    pub step: Vec<u32>,
    /// The phase.
    pub phase: Vec<GaitPhase>,
    /// The hip's position from the foot behind the reference foot at 0 %, m.
    pub hip_x: Vec<f64>,
    /// The hip's horizontal speed, m/s.
    pub hip_velocity: Vec<f64>,
    /// The reference foot's vertical force, N.
    pub vertical_reference: Vec<f64>,
    /// Its fore-aft force, N.
    pub fore_aft_reference: Vec<f64>,
    /// The other foot's vertical force, N.
    pub vertical_other: Vec<f64>,
    /// Its fore-aft force, N.
    pub fore_aft_other: Vec<f64>,
}

/// One step.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct StepAnswer {
    /// Its figures.
    pub summary: StepSummary,
    /// The legs' work.
    pub work: StepWork,
    /// The forces at each hand-over.
    pub hand_overs: HandOvers,
    /// The constraints over the whole step.
    pub constraints: StepConstraints,
    /// Touchdown to touchdown.
    pub trajectory: StepTrajectory,
}

/// How a periodic gait was solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum PeriodicMethod {
    /// One unknown: Newton's method safeguarded by a bracket.
    NewtonBracketed,
    /// Several: damped Newton with a backtracking line search.
    NewtonLineSearch,
}

/// A target of a periodic gait.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum GaitTarget {
    /// The step's mean speed, m/s.
    SpeedMean,
    /// The cadence, steps/min.
    Cadence,
    /// `dsp_duration / step_duration`, dimensionless.
    DspFraction,
}

impl GaitTarget {
    fn of(k: TargetKind) -> GaitTarget {
        match k {
            TargetKind::SpeedMean => GaitTarget::SpeedMean,
            TargetKind::Cadence => GaitTarget::Cadence,
            TargetKind::DspFraction => GaitTarget::DspFraction,
        }
    }
}

/// A condition of the periodic problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum GaitCondition {
    /// `speed_next − speed_start`, m/s.
    Periodicity,
    /// The step's mean speed minus its target, m/s.
    SpeedMean,
    /// The cadence minus its target, steps/min.
    Cadence,
    /// The DSP fraction minus its target.
    DspFraction,
}

/// An unknown, solved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SolvedInput {
    /// Which input.
    pub input: GaitVariable,
    /// The first guess (the value given, or for a subject the geometric guess).
    pub guess: f64,
    /// The periodic gait's value, in the input's unit.
    pub value: f64,
}

/// A target and its value.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct TargetValue {
    /// Which.
    pub target: GaitTarget,
    /// Its value, in `unit`.
    pub value: f64,
    /// `m/s`, `steps/min` or `1`.
    pub unit: String,
}

/// One condition's residual at the answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GaitResidual {
    /// Which condition.
    pub condition: GaitCondition,
    /// Its residual, in `unit` (at most 1e-10 in size).
    pub value: f64,
    /// `m/s`, `steps/min` or `1`.
    pub unit: String,
}

/// How the periodic gait was found.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PeriodicAnswer {
    /// The method.
    pub method: PeriodicMethod,
    /// The unknowns.
    pub unknowns: Vec<SolvedInput>,
    /// The targets.
    pub targets: Vec<TargetValue>,
    /// Every condition's residual, from the step's own figures.
    pub residuals: Vec<GaitResidual>,
    /// Newton iterations.
    pub iterations: usize,
    /// Evaluations of the step with its exact derivatives.
    pub evaluations: usize,
}

/// Where an input of the gait came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum InputOrigin {
    /// The request gave it.
    Given,
    /// A default (the table's, or for a subject the cited one in `rule`).
    Default,
    /// Derived from given inputs by the rule in `rule`.
    Derived,
    /// Solved for (a periodic gait's unknown).
    Solved,
}

impl InputOrigin {
    fn of(o: Origin) -> InputOrigin {
        match o {
            Origin::Given => InputOrigin::Given,
            Origin::Default => InputOrigin::Default,
            Origin::Derived => InputOrigin::Derived,
            Origin::Solved => InputOrigin::Solved,
        }
    }
}

/// One input of the gait as solved, with its origin.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GaitInput {
    /// Its name (the API's).
    pub name: String,
    /// Its value, in `unit`.
    pub value: f64,
    /// Its unit (`1` for a number).
    pub unit: String,
    /// Where it came from.
    pub origin: InputOrigin,
    /// The rule or source of a default or derived value.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub rule: Option<String>,
}

/// Whether a sweep point has a periodic gait.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum GaitPointStatus {
    /// A periodic gait.
    Ok,
    /// None: see `error`.
    Error,
}

/// One point of a sweep of gaits: its periodic gait's figures, or why it has none.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GaitSweepPoint {
    /// The varied value (m or m/s).
    pub value: f64,
    /// Whether it has a periodic gait.
    pub status: GaitPointStatus,
    /// Why not.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub error: Option<String>,
    /// The solved start speed, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub speed_start: Option<f64>,
    /// The solved rear angle, rad.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub theta_rear_start: Option<f64>,
    /// The solved front angle, rad.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub theta_front_end: Option<f64>,
    /// Step length, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub foot_separation: Option<f64>,
    /// The step's duration, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub step_duration: Option<f64>,
    /// The step's mean speed, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub step_speed_mean: Option<f64>,
    /// The cadence, steps/min.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub cadence: Option<f64>,
    /// `dsp_duration / step_duration`, dimensionless.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub dsp_fraction: Option<f64>,
    /// Positive work of both legs per step, J.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub work_positive: Option<f64>,
    /// Positive work per metre, J/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub positive_per_metre: Option<f64>,
    /// Mechanical cost of transport, dimensionless.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub cost_of_transport: Option<f64>,
    /// Whether the step holds (unilateral and friction).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub feasible: Option<bool>,
    /// Newton iterations.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub iterations: Option<usize>,
}

/// A sweep of periodic gaits.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GaitSweep {
    /// The curve.
    pub curve: GaitCurve,
    /// What `value` is: `foot_separation` or `speed_mean`.
    pub varied: String,
    /// The points, in the order given.
    pub points: Vec<GaitSweepPoint>,
    /// The least-squares slope of `ln work_positive` against `ln value` over the points with a
    /// gait (at least two): the exponent `k` of `W⁺ ∝ value^k`, dimensionless. Absent with fewer.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub work_exponent: Option<f64>,
}

/// `POST /gait`'s answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GaitResponse {
    /// Which form the request took.
    pub form: GaitForm,
    /// The step (for a periodic or a subject's gait, the periodic step). Absent for a sweep.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub step: Option<StepAnswer>,
    /// How the periodic gait was found (periodic and subject forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub periodic: Option<PeriodicAnswer>,
    /// The stride, 0–100 % (periodic and subject forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub stride: Option<StrideTable>,
    /// Every input of the step as solved, with its origin (not for a sweep).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub step_inputs: Option<Vec<GaitInput>>,
    /// The sweep (sweep form).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(nullable = false))]
    pub sweep: Option<GaitSweep>,
    /// The unit of every quantity above, by its dotted path.
    pub units: Units,
    /// Valid inputs that are probably not what was meant; empty when there is none.
    pub warnings: Vec<Warning>,
    /// The complete request answered, every default filled in.
    pub inputs: GaitRequest,
    /// Provenance.
    pub meta: Meta,
}

/// What a prepared request runs.
#[derive(Debug, Clone, PartialEq)]
enum Job {
    Step(StepParams),
    Periodic(PeriodicProblem),
    Subject(SubjectInput),
    Sweep(PeriodicProblem, gait::Varied, Vec<f64>),
}

/// A validated `/gait` request.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedGait {
    hash: String,
    canonical: GaitRequest,
    form: GaitForm,
    work: Job,
    /// The step's inputs as given (for the origins and the warnings).
    given: Vec<solver::params::Parameter>,
    input: Option<ParamsInput>,
    warnings: Vec<solver_warnings::Warning>,
    /// The warnings about the gait's own quantities (a subject's mass and speed, a target or a
    /// sweep's speeds), at their fields: before the step's.
    stated: Vec<Warning>,
    numerics: solver::Numerics,
    options: StepOptions,
}

/// The DSP fraction of a sweep's gaits unless given (a subject's).
pub const SWEEP_DSP_FRACTION_DEFAULT: f64 = gait::subject::DSP_FRACTION_DEFAULT;

/// Where a gait's problems are in a request of this form.
fn field_path(form: GaitForm, field: GaitField) -> String {
    match field {
        GaitField::Input(p) => format!("params.{}", p.name()),
        GaitField::Unknowns => "periodic.solve_for".into(),
        GaitField::Target(k) => match form {
            GaitForm::Subject => format!("subject.{}", k.name()),
            GaitForm::Sweep => match k {
                TargetKind::DspFraction => "vary.dsp_fraction".into(),
                TargetKind::Cadence => "vary.cadence".into(),
                TargetKind::SpeedMean => "vary.speed_mean".into(),
            },
            _ => format!("periodic.{}", k.name()),
        },
        GaitField::Subject(f) => format!("subject.{}", f.name()),
        GaitField::Varied => "vary.curve".into(),
        GaitField::SamplesPerPhase => "samples_per_phase".into(),
    }
}

/// The field errors of a gait's invalid inputs in a request of this form: the DSP inputs' under
/// `params` (or `subject` for a subject, whose step they are derived from).
fn invalid(form: GaitForm, e: InvalidGait, errors: &mut Errors) {
    let prefix = if form == GaitForm::Subject {
        "subject"
    } else {
        "params"
    };
    let paths = crate::error::Paths {
        params: prefix,
        inputs: "inputs",
    };
    for f in e.params.0 {
        errors.push(paths.of(&f.field), f.message);
    }
    for p in e.problems {
        errors.push(field_path(form, p.field), p.message);
    }
}

/// A gait's failure as the answer's error: every failure that the inputs explain is a 422 naming
/// the input to change.
fn gait_error(form: GaitForm, e: GaitError, found: &[solver_warnings::Warning]) -> ApiError {
    let mut errors = Errors::default();
    match e {
        GaitError::Invalid(e) => invalid(form, e, &mut errors),
        GaitError::NoDsp(reason) => {
            return ApiError::NoDsp(reason, Vec::new()).with_warnings(found);
        }
        GaitError::DeadlineExceeded => return ApiError::Deadline(None),
        GaitError::NoStep { message, .. } => {
            let field = if form == GaitForm::Subject {
                "subject.speed_mean"
            } else {
                "params.speed_start"
            };
            errors.push(field, message);
        }
        GaitError::DependentTargets { message, pair } => {
            for k in [pair.0, pair.1] {
                errors.push(field_path(form, GaitField::Target(k)), message.clone());
            }
        }
        GaitError::NoPeriodicGait { message, .. } => {
            let field = match form {
                GaitForm::Subject => "subject",
                GaitForm::Sweep => "vary.values",
                _ => "periodic.solve_for",
            };
            errors.push(field, message);
        }
    }
    ApiError::from(errors)
}

impl PreparedGait {
    /// The complete request, every default filled in (the answer's `inputs`).
    pub fn canonical(&self) -> &GaitRequest {
        &self.canonical
    }
}

/// The step's inputs of a request: the table's defaults, the front force at `constant_height`
/// unless given.
fn step_input(params: &Params) -> ParamsInput {
    let mut input = params.resolve();
    if params.front_force_end.is_none() {
        input.front_force_end = FrontForceEnd::ConstantHeight;
    }
    input
}

impl Endpoint for PreparedGait {
    const ROUTE: &'static str = "/gait";
    type Response = GaitResponse;
    #[cfg(feature = "csv")]
    const CSV: Option<fn(&GaitResponse) -> String> = Some(csv);
    #[cfg(feature = "arrow")]
    const ARROW: Option<super::arrow::Form<GaitResponse>> = Some(arrow);

    /// A gait is a step (or a stride) of at most `2 × 5,001` samples of 10 numbers, or a sweep of
    /// at most 200 points of a few figures.
    fn cost(&self) -> Cost {
        let samples = 4 * self.options.samples_per_phase as u64;
        let points = match &self.work {
            Job::Sweep(_, _, values) => values.len() as u64,
            _ => 1,
        };
        let bytes = super::BYTES_PER_POINT * points + samples * 10 * 48;
        // In solves: a step is one DSP; a periodic gait a Newton solve of a few iterations,
        // each a step and its derivatives (about ten DSPs in all); a sweep that per point.
        let work = match &self.work {
            Job::Step(_) => 1,
            _ => 10 * points,
        };
        Cost {
            whole: bytes,
            streamed: bytes,
            output: bytes / 2,
            work,
        }
    }

    type Request = GaitRequest;

    fn from_request(request: GaitRequest) -> Result<Self, ApiError> {
        let mut errors = Errors::default();
        let samples = Count::GaitSamples.or_default(request.samples_per_phase);
        errors.count("samples_per_phase", Count::GaitSamples, samples);
        let numerics = solver::Numerics::parse(&request.numerics.resolve())
            .map_err(|e| errors.solver(crate::error::Paths::REQUEST, &e))
            .ok();
        let form = match (&request.subject, &request.periodic, &request.vary) {
            (Some(_), _, _) => GaitForm::Subject,
            (None, _, Some(_)) => GaitForm::Sweep,
            (None, Some(_), None) => GaitForm::Periodic,
            (None, None, None) => GaitForm::Step,
        };
        if request.subject.is_some() {
            if request.params.is_some() {
                errors.push(
                    "params",
                    "give a subject or params, not both: a subject's gait takes its inputs \
                     from subject",
                );
            }
            if request.periodic.is_some() {
                errors.push(
                    "periodic",
                    "a subject's gait is periodic already (solving for speed_start, \
                     theta_rear_start and theta_front_end); leave periodic out",
                );
            }
            if request.vary.is_some() {
                errors.push("vary", "a sweep starts from params, not from a subject");
            }
        } else if request.vary.is_some() && request.periodic.is_some() {
            errors.push(
                "periodic",
                "a sweep's gaits are periodic already (solving for speed_start, \
                 theta_rear_start and theta_front_end); leave periodic out",
            );
        }
        let params = request.params.unwrap_or_default();
        let input = (form != GaitForm::Subject).then(|| step_input(&params));
        let mut found = Vec::new();
        let mut work = None;
        match form {
            GaitForm::Subject => {
                let s = request.subject.expect("the subject form");
                let stature = match (s.hip_height, s.leg_length) {
                    (Some(y0), None) => Some(Stature::HipHeight(y0)),
                    (None, Some(l)) => Some(Stature::LegLength(l)),
                    (Some(_), Some(_)) => {
                        errors.push(
                            "subject.leg_length",
                            "give hip_height or leg_length, not both",
                        );
                        None
                    }
                    (None, None) => {
                        errors.push(
                            "subject.hip_height",
                            "give hip_height (m), or leg_length (m) for the hip height of two \
                             straight legs spanning the step",
                        );
                        None
                    }
                };
                if let Some(stature) = stature {
                    work = Some(Job::Subject(s.input(stature)));
                }
            }
            _ => {
                let input = input.expect("a params form");
                match StepParams::parse(&input) {
                    Ok(step) => {
                        found = solver_warnings::of_inputs(&input, step.params());
                        work = match (&request.periodic, &request.vary) {
                            (_, Some(vary)) => sweep_problem(step, vary, &mut errors),
                            (Some(periodic), None) => {
                                periodic_problem(step, periodic, &mut errors).map(Job::Periodic)
                            }
                            (None, None) => Some(Job::Step(step)),
                        };
                    }
                    Err(e) => invalid(form, e, &mut errors),
                }
            }
        }
        let stated = stated_warnings(&request, form);
        let canonical = canonical(&request, form, &params);
        match (work, numerics) {
            (Some(work), Some(numerics)) if errors.0.is_empty() => Ok(PreparedGait {
                hash: hash_of(&canonical),
                canonical,
                form,
                work,
                given: params.given(),
                input,
                warnings: found,
                stated,
                numerics,
                options: StepOptions {
                    samples_per_phase: samples,
                },
            }),
            (Some(_), Some(_)) => Err(errors.into()),
            _ if errors.0.is_empty() => Err(ApiError::Internal),
            _ => Err(errors.into()),
        }
    }

    fn warnings(response: &GaitResponse) -> &[Warning] {
        &response.warnings
    }

    fn hash(&self) -> &str {
        &self.hash
    }

    fn run(&self, deadline: Deadline) -> Result<GaitResponse, ApiError> {
        let failed = |e| match gait_error(self.form, e, &self.warnings) {
            ApiError::NoDsp(reason, found) => {
                ApiError::NoDsp(reason, [self.stated.clone(), found].concat())
            }
            other => other,
        };
        let mut found = self.warnings.clone();
        let mut units = Units::new();
        let (step, periodic, stride, step_inputs, sweep) = match &self.work {
            Job::Step(point) => {
                let step = gait::solve_step(point, &self.numerics, self.options, deadline)
                    .map_err(failed)?;
                found.extend(solver_warnings::of_solution(&step.dsp));
                let origins = self.origins(&step, &[]);
                (Some(step_answer(&step)), None, None, Some(origins), None)
            }
            Job::Periodic(problem) => {
                let g = gait::solve_periodic(problem, &self.numerics, self.options, deadline)
                    .map_err(failed)?;
                found.extend(solver_warnings::of_solution(&g.step.dsp));
                let origins = self.origins(&g.step, problem.unknowns());
                (
                    Some(step_answer(&g.step)),
                    Some(periodic_answer(&g)),
                    Some(stride_table(&g)),
                    Some(origins),
                    None,
                )
            }
            Job::Subject(subject) => {
                let s = gait::subject_gait(subject, &self.numerics, self.options, deadline)
                    .map_err(failed)?;
                found.extend(solver_warnings::of_solution(&s.gait.step.dsp));
                let origins = s
                    .inputs
                    .iter()
                    .map(|e| GaitInput {
                        name: e.name.to_string(),
                        value: e.value,
                        unit: if e.unit.is_empty() { "1" } else { e.unit }.to_string(),
                        origin: InputOrigin::of(e.origin),
                        rule: e.rule.map(str::to_string),
                    })
                    .collect();
                (
                    Some(step_answer(&s.gait.step)),
                    Some(periodic_answer(&s.gait)),
                    Some(stride_table(&s.gait)),
                    Some(origins),
                    None,
                )
            }
            Job::Sweep(problem, varied, values) => {
                let results = gait::sweep_gaits(
                    problem,
                    *varied,
                    values,
                    &self.numerics,
                    self.options,
                    deadline,
                );
                let mut points = Vec::with_capacity(values.len());
                for (value, r) in values.iter().zip(results) {
                    points.push(match r {
                        Ok(g) => sweep_point(*value, &g),
                        Err(GaitError::DeadlineExceeded) => return Err(ApiError::Deadline(None)),
                        Err(e) => GaitSweepPoint {
                            error: Some(error_text(self.form, e)),
                            ..empty_point(*value)
                        },
                    });
                }
                let curve = match self.canonical.vary.as_ref().map(|v| v.curve) {
                    Some(c) => c,
                    None => return Err(ApiError::Internal),
                };
                let work_exponent = exponent(&points);
                (
                    None,
                    None,
                    None,
                    None,
                    Some(GaitSweep {
                        curve,
                        varied: varied.name().to_string(),
                        points,
                        work_exponent,
                    }),
                )
            }
        };
        if step.is_some() {
            units::add(&mut units, "step", &STEP_UNITS);
            for (path, unit) in units::SOLUTION.iter() {
                if let Some(rest) = path.strip_prefix("constraints.") {
                    units.insert(format!("step.constraints.dsp.{rest}"), unit.to_string());
                }
                if let Some(rest) = path.strip_prefix("summary.work.") {
                    units.insert(format!("step.work.dsp.{rest}"), unit.to_string());
                }
            }
        }
        if periodic.is_some() {
            units::add(&mut units, "stride", &STRIDE_UNITS);
        }
        if sweep.is_some() {
            units::add(&mut units, "sweep", &SWEEP_UNITS);
        }
        Ok(GaitResponse {
            form: self.form,
            step,
            periodic,
            stride,
            step_inputs,
            sweep,
            units,
            warnings: [self.stated.clone(), warnings::of(&found)].concat(),
            inputs: self.canonical.clone(),
            meta: Meta::new(&self.hash),
        })
    }
}

impl PreparedGait {
    /// Every input of a step solved from `params`, with its origin.
    fn origins(&self, step: &gait::Step, unknowns: &[Variable]) -> Vec<GaitInput> {
        use solver::params::Parameter;
        let p = step.params.params();
        let mut out = Vec::new();
        for parameter in [
            Parameter::Gravity,
            Parameter::HipHeight,
            Parameter::Mass,
            Parameter::FootSeparation,
            Parameter::ThetaRearStart,
            Parameter::SpeedStart,
            Parameter::ThetaFrontEnd,
            Parameter::FrontForceEnd,
            Parameter::MinNormalForce,
            Parameter::FrictionCoefficient,
        ] {
            let solved = unknowns.iter().any(|v| v.parameter() == parameter);
            let given = self.given.contains(&parameter)
                || (parameter == Parameter::SpeedStart
                    && self.given.contains(&Parameter::ThetaDotRearStart));
            let (origin, rule) = if solved {
                (InputOrigin::Solved, None)
            } else if parameter == Parameter::FrontForceEnd {
                (
                    if given {
                        InputOrigin::Given
                    } else {
                        InputOrigin::Default
                    },
                    Some(
                        "constant_height: mass * gravity / cos theta_front_end, the single \
                         support's force at lift-off"
                            .to_string(),
                    ),
                )
            } else if parameter == Parameter::SpeedStart
                && self.given.contains(&Parameter::ThetaDotRearStart)
            {
                (
                    InputOrigin::Derived,
                    Some(
                        "speed_start = -hip_height * theta_dot_rear_start / cos^2 \
                         theta_rear_start"
                            .to_string(),
                    ),
                )
            } else if given {
                (InputOrigin::Given, None)
            } else {
                (InputOrigin::Default, None)
            };
            out.push(GaitInput {
                name: parameter.name().to_string(),
                value: parameter.get(p),
                unit: match units::of_parameter(parameter) {
                    "" => "1",
                    u => u,
                }
                .to_string(),
                origin,
                rule,
            });
        }
        out
    }
}

/// A periodic problem from the request's `periodic`.
fn periodic_problem(
    step: StepParams,
    spec: &PeriodicSpec,
    errors: &mut Errors,
) -> Option<PeriodicProblem> {
    let unknowns: Vec<Variable> = spec.solve_for.list().iter().map(|v| v.solver()).collect();
    let targets: Vec<gait::Target> = [
        (TargetKind::SpeedMean, spec.speed_mean),
        (TargetKind::Cadence, spec.cadence),
        (TargetKind::DspFraction, spec.dsp_fraction),
    ]
    .into_iter()
    .filter_map(|(kind, v)| v.map(|value| gait::Target { kind, value }))
    .collect();
    match PeriodicProblem::new(step, &unknowns, &targets) {
        Ok(p) => Some(p),
        Err(e) => {
            let ApiError::Invalid(found) = gait_error(GaitForm::Periodic, e, &[]) else {
                errors.push("periodic", "is not a periodic problem");
                return None;
            };
            for f in found {
                errors.push(f.field, f.message);
            }
            None
        }
    }
}

/// A sweep's problem from the request's `vary`.
fn sweep_problem(step: StepParams, vary: &GaitVary, errors: &mut Errors) -> Option<Job> {
    let before = errors.0.len();
    let (n, most) = (vary.values.len(), Total::GaitSweepPoints.limit());
    if n == 0 || n > most {
        errors.push(
            "vary.values",
            format!("must hold 1 to {most} values, got {n}"),
        );
    }
    let curve = match vary.curve {
        GaitCurve::StepLengthAtCadence => match vary.cadence {
            Some(c) => Some(ClassicCurve::StepLengthAtCadence(c)),
            None => {
                errors.push(
                    "vary.cadence",
                    "is required for step_length_at_cadence (steps/min)",
                );
                None
            }
        },
        GaitCurve::StepLengthAtSpeed => match vary.speed_mean {
            Some(v) => Some(ClassicCurve::StepLengthAtSpeed(v)),
            None => {
                errors.push(
                    "vary.speed_mean",
                    "is required for step_length_at_speed (m/s)",
                );
                None
            }
        },
        GaitCurve::SpeedAtStepLength => Some(ClassicCurve::SpeedAtStepLength),
    };
    for (name, given, wanted) in [
        (
            "cadence",
            vary.cadence.is_some(),
            vary.curve == GaitCurve::StepLengthAtCadence,
        ),
        (
            "speed_mean",
            vary.speed_mean.is_some(),
            vary.curve == GaitCurve::StepLengthAtSpeed,
        ),
    ] {
        if given && !wanted {
            errors.push(
                format!("vary.{name}"),
                "is not a setting of this curve: leave it out",
            );
        }
    }
    for (k, v) in vary.values.iter().enumerate() {
        if !(v.is_finite() && *v > 0.0) {
            errors.push(
                format!("vary.values[{k}]"),
                format!(
                    "must be a positive number, got {}",
                    solver::params::number(*v)
                ),
            );
        }
    }
    let fraction = vary.dsp_fraction.unwrap_or(SWEEP_DSP_FRACTION_DEFAULT);
    let curve = curve?;
    match curve.problem(step, fraction) {
        Ok((problem, varied)) if errors.0.len() == before => {
            Some(Job::Sweep(problem, varied, vary.values.clone()))
        }
        Ok(_) => None,
        Err(e) => {
            if let ApiError::Invalid(found) = gait_error(GaitForm::Sweep, e, &[]) {
                for f in found {
                    errors.push(f.field, f.message);
                }
            }
            None
        }
    }
}

/// The warnings about a gait's own quantities that look like a unit slip: a subject's mass
/// (grams) and speed, a periodic target's, a sweep's fixed speed and the speeds it goes through
/// (km/h); each at its field, a sweep's speeds gathered with the indices of the values.
fn stated_warnings(request: &GaitRequest, form: GaitForm) -> Vec<Warning> {
    let speed = |name: &str, v: f64| solver_warnings::speed_looks_like_km_per_hour(name, v);
    let target = |k: TargetKind| field_path(form, GaitField::Target(k));
    let mut found = Vec::new();
    if let Some(s) = &request.subject {
        let mass = solver_warnings::mass_looks_like_grams(SubjectField::Mass.name(), s.mass);
        found.extend(mass.map(|w| Warning::at(&w, "subject.mass")));
        let speed = speed(SubjectField::SpeedMean.name(), s.speed_mean);
        found.extend(speed.map(|w| Warning::at(&w, target(TargetKind::SpeedMean))));
        return found;
    }
    if let Some(v) = request.periodic.as_ref().and_then(|p| p.speed_mean) {
        let w = speed(TargetKind::SpeedMean.name(), v);
        found.extend(w.map(|w| Warning::at(&w, target(TargetKind::SpeedMean))));
    }
    if let Some(vary) = &request.vary {
        if let Some(v) = vary.speed_mean {
            let w = speed(TargetKind::SpeedMean.name(), v);
            found.extend(w.map(|w| Warning::at(&w, target(TargetKind::SpeedMean))));
        }
        if vary.curve == GaitCurve::SpeedAtStepLength {
            let mut values = vary
                .values
                .iter()
                .enumerate()
                .filter_map(|(i, v)| speed(TargetKind::SpeedMean.name(), *v).map(|w| (i, w)));
            if let Some((first, w)) = values.next() {
                let mut points = vec![first];
                points.extend(values.map(|(i, _)| i));
                found.push(Warning {
                    points: Some(points),
                    ..Warning::at(&w, "vary.values")
                });
            }
        }
    }
    found
}

/// The canonical request: every default written out.
fn canonical(request: &GaitRequest, form: GaitForm, params: &Params) -> GaitRequest {
    GaitRequest {
        params: (form != GaitForm::Subject).then(|| Params::from(&step_input(params))),
        numerics: request.numerics.canonical(),
        periodic: request.periodic.as_ref().map(|p| PeriodicSpec {
            solve_for: SolveFor::Many(p.solve_for.list()),
            ..p.clone()
        }),
        subject: request.subject.map(|s| {
            let base = solver::params::paper_input();
            SubjectSpec {
                dsp_fraction: Some(
                    s.dsp_fraction
                        .unwrap_or(gait::subject::DSP_FRACTION_DEFAULT),
                ),
                gravity: Some(s.gravity.unwrap_or(gait::subject::GRAVITY_DEFAULT)),
                min_normal_force: Some(s.min_normal_force.unwrap_or(base.min_normal_force.into())),
                friction_coefficient: Some(
                    s.friction_coefficient.unwrap_or(base.friction_coefficient),
                ),
                ..s
            }
        }),
        vary: request.vary.as_ref().map(|v| GaitVary {
            dsp_fraction: Some(v.dsp_fraction.unwrap_or(SWEEP_DSP_FRACTION_DEFAULT)),
            ..v.clone()
        }),
        samples_per_phase: Some(Count::GaitSamples.or_default(request.samples_per_phase)),
    }
}

/// A sweep point's error, in words with the field it is about.
pub(crate) fn error_text(form: GaitForm, e: GaitError) -> String {
    match gait_error(form, e, &[]) {
        ApiError::Invalid(errors) => errors
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("; "),
        other => other.to_string(),
    }
}

fn empty_point(value: f64) -> GaitSweepPoint {
    GaitSweepPoint {
        value,
        status: GaitPointStatus::Error,
        error: None,
        speed_start: None,
        theta_rear_start: None,
        theta_front_end: None,
        foot_separation: None,
        step_duration: None,
        step_speed_mean: None,
        cadence: None,
        dsp_fraction: None,
        work_positive: None,
        positive_per_metre: None,
        cost_of_transport: None,
        feasible: None,
        iterations: None,
    }
}

fn sweep_point(value: f64, g: &gait::PeriodicGait) -> GaitSweepPoint {
    let p = g.step.params.params();
    let s = &g.step.summary;
    GaitSweepPoint {
        value,
        status: GaitPointStatus::Ok,
        error: None,
        speed_start: Some(p.speed_start()),
        theta_rear_start: Some(p.theta_rear_start()),
        theta_front_end: Some(p.theta_front_end()),
        foot_separation: Some(p.foot_separation()),
        step_duration: Some(s.step_duration),
        step_speed_mean: Some(s.speed_mean),
        cadence: Some(s.cadence),
        dsp_fraction: Some(s.dsp_fraction),
        work_positive: Some(g.step.work.total.positive),
        positive_per_metre: Some(g.step.work.positive_per_metre),
        cost_of_transport: Some(g.step.work.cost_of_transport),
        feasible: Some(g.step.constraints.feasible),
        iterations: Some(g.iterations),
    }
}

/// The least-squares slope of `ln W⁺` on `ln value`.
fn exponent(points: &[GaitSweepPoint]) -> Option<f64> {
    let pairs: Vec<(f64, Option<f64>)> =
        points.iter().map(|p| (p.value, p.work_positive)).collect();
    work_exponent(&pairs)
}

/// A sweep's `work_exponent` from its points' `(value, work_positive)` in order: the slope of
/// `ln work_positive` against `ln value` by least squares over the points with positive work,
/// `None` with fewer than two or all at one value. What a `/gait` sweep answers, for a sweep
/// solved in pieces (the points of every piece, in order).
pub fn work_exponent(points: &[(f64, Option<f64>)]) -> Option<f64> {
    let xy: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|&(value, work)| work.filter(|w| *w > 0.0).map(|w| (value.ln(), w.ln())))
        .collect();
    if xy.len() < 2 {
        return None;
    }
    let n = xy.len() as f64;
    let (mx, my) = (
        xy.iter().map(|p| p.0).sum::<f64>() / n,
        xy.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

fn work_split(w: &solver::solution::WorkSplit) -> WorkSplit {
    solution::split(w)
}

fn hand_over(h: &gait::step::HandOver) -> HandOver {
    HandOver {
        time: h.time,
        carrying_before: h.carrying_before,
        carrying_after: h.carrying_after,
        other_before: h.other_before,
        other_after: h.other_after,
        jump: h.jump(),
    }
}

/// A step's figures, as `/gait` answers them (also `/fit`'s periodic gait's).
pub(crate) fn step_summary(step: &gait::Step) -> StepSummary {
    let s = &step.summary;
    StepSummary {
        dsp_duration: s.dsp_duration,
        ssp_duration: s.ssp_duration,
        step_duration: s.step_duration,
        speed_start: s.speed_start,
        speed_lift_off: s.speed_lift_off,
        speed_next: s.speed_next,
        speed_mismatch: s.speed_mismatch,
        ssp_speed_min: s.ssp_speed_min,
        mid_stance_time: s.mid_stance_time,
        step_speed_mean: s.speed_mean,
        dsp_speed_mean: step.dsp.summary.speed_mean,
        cadence: s.cadence,
        dsp_fraction: s.dsp_fraction,
        orbital_energy: s.orbital_energy,
    }
}

fn step_answer(step: &gait::Step) -> StepAnswer {
    let w = &step.work;
    let c = &step.constraints;
    let mut trajectory = StepTrajectory::default();
    for x in &step.trajectory {
        trajectory.t.push(x.t);
        trajectory.phase.push(GaitPhase::of(x.phase));
        trajectory.hip_x.push(x.hip_x);
        trajectory.hip_velocity.push(x.hip_velocity);
        trajectory.vertical_trailing.push(x.trailing.vertical);
        trajectory.fore_aft_trailing.push(x.trailing.fore_aft);
        trajectory.vertical_leading.push(x.leading.vertical);
        trajectory.fore_aft_leading.push(x.leading.fore_aft);
    }
    StepAnswer {
        summary: step_summary(step),
        work: StepWork {
            dsp: Work {
                rear: work_split(&w.dsp.rear),
                front: work_split(&w.dsp.front),
                total: work_split(&w.dsp.total),
                combined_limbs: work_split(&w.dsp.combined_limbs),
            },
            ssp: work_split(&w.ssp),
            trailing: work_split(&w.trailing),
            leading: work_split(&w.leading),
            total: work_split(&w.total),
            positive_per_metre: w.positive_per_metre,
            cost_of_transport: w.cost_of_transport,
        },
        hand_overs: HandOvers {
            touchdown: hand_over(&step.hand_overs.touchdown),
            lift_off: hand_over(&step.hand_overs.lift_off),
            next_touchdown: hand_over(&step.hand_overs.next_touchdown),
        },
        constraints: StepConstraints {
            feasible: c.feasible,
            dsp: DspConstraints::from(&c.dsp),
            ssp_min_normal_force: c.ssp_min_normal_force,
            ssp_unilateral_ok: c.ssp_unilateral_ok,
            ssp_friction_ratio_max: c.ssp_friction_ratio_max,
            ssp_friction_time: c.ssp_friction_time,
            ssp_friction_ok: c.ssp_friction_ok,
            friction_ratio_max: c.friction_ratio_max,
            verdict: c.verdict.clone(),
        },
        trajectory,
    }
}

fn unit_of(kind_unit: &str) -> String {
    if kind_unit.is_empty() { "1" } else { kind_unit }.to_string()
}

fn periodic_answer(g: &gait::PeriodicGait) -> PeriodicAnswer {
    PeriodicAnswer {
        method: match g.method {
            NewtonMethod::Bracketed => PeriodicMethod::NewtonBracketed,
            NewtonMethod::LineSearch => PeriodicMethod::NewtonLineSearch,
        },
        unknowns: g
            .unknowns
            .iter()
            .map(|u| SolvedInput {
                input: GaitVariable::of(u.variable),
                guess: u.guess,
                value: u.value,
            })
            .collect(),
        targets: g
            .targets
            .iter()
            .map(|t| TargetValue {
                target: GaitTarget::of(t.kind),
                value: t.value,
                unit: unit_of(t.kind.unit()),
            })
            .collect(),
        residuals: g
            .residuals
            .iter()
            .map(|r| GaitResidual {
                condition: match r.condition {
                    gait::Condition::Periodicity => GaitCondition::Periodicity,
                    gait::Condition::Target(TargetKind::SpeedMean) => GaitCondition::SpeedMean,
                    gait::Condition::Target(TargetKind::Cadence) => GaitCondition::Cadence,
                    gait::Condition::Target(TargetKind::DspFraction) => GaitCondition::DspFraction,
                },
                value: r.value,
                unit: unit_of(r.condition.unit()),
            })
            .collect(),
        iterations: g.iterations,
        evaluations: g.evaluations,
    }
}

fn stride_table(g: &gait::PeriodicGait) -> StrideTable {
    let mut t = StrideTable::default();
    for s in g.stride() {
        t.percent.push(s.percent);
        t.t.push(s.t);
        t.step.push(s.step as u32);
        t.phase.push(GaitPhase::of(s.phase));
        t.hip_x.push(s.hip_x);
        t.hip_velocity.push(s.hip_velocity);
        t.vertical_reference.push(s.reference.vertical);
        t.fore_aft_reference.push(s.reference.fore_aft);
        t.vertical_other.push(s.other.vertical);
        t.fore_aft_other.push(s.other.fore_aft);
    }
    t
}

/// The units of a step's figures below `step` (the DSP's work and constraints are added from
/// `units::SOLUTION`).
pub const STEP_UNITS: [(&str, &str); 45] = [
    ("summary.dsp_duration", "s"),
    ("summary.ssp_duration", "s"),
    ("summary.step_duration", "s"),
    ("summary.speed_start", "m/s"),
    ("summary.speed_lift_off", "m/s"),
    ("summary.speed_next", "m/s"),
    ("summary.speed_mismatch", "m/s"),
    ("summary.ssp_speed_min", "m/s"),
    ("summary.mid_stance_time", "s"),
    ("summary.step_speed_mean", "m/s"),
    ("summary.dsp_speed_mean", "m/s"),
    ("summary.cadence", "steps/min"),
    ("summary.dsp_fraction", "1"),
    ("summary.orbital_energy", "m^2/s^2"),
    ("work.ssp.positive", "J"),
    ("work.ssp.negative", "J"),
    ("work.ssp.net", "J"),
    ("work.trailing.positive", "J"),
    ("work.trailing.negative", "J"),
    ("work.trailing.net", "J"),
    ("work.leading.positive", "J"),
    ("work.leading.negative", "J"),
    ("work.leading.net", "J"),
    ("work.total.positive", "J"),
    ("work.total.negative", "J"),
    ("work.total.net", "J"),
    ("work.positive_per_metre", "J/m"),
    ("work.cost_of_transport", "1"),
    ("hand_overs.time", "s"),
    ("hand_overs.carrying_before", "N"),
    ("hand_overs.carrying_after", "N"),
    ("hand_overs.other_before", "N"),
    ("hand_overs.other_after", "N"),
    ("hand_overs.jump", "N"),
    ("constraints.ssp_min_normal_force", "N"),
    ("constraints.ssp_friction_ratio_max", "1"),
    ("constraints.ssp_friction_time", "s"),
    ("constraints.friction_ratio_max", "1"),
    ("trajectory.t", "s"),
    ("trajectory.hip_x", "m"),
    ("trajectory.hip_velocity", "m/s"),
    ("trajectory.vertical_trailing", "N"),
    ("trajectory.fore_aft_trailing", "N"),
    ("trajectory.vertical_leading", "N"),
    ("trajectory.fore_aft_leading", "N"),
];

/// The stride's columns with their units (the CSV's and Arrow's columns, in order; `step` and
/// `phase` have none).
pub const STRIDE_UNITS: [(&str, &str); 8] = [
    ("percent", "%"),
    ("t", "s"),
    ("hip_x", "m"),
    ("hip_velocity", "m/s"),
    ("vertical_reference", "N"),
    ("fore_aft_reference", "N"),
    ("vertical_other", "N"),
    ("fore_aft_other", "N"),
];

/// The stride table's columns, in order.
pub const STRIDE_COLUMNS: [&str; 10] = [
    "percent",
    "t",
    "step",
    "phase",
    "hip_x",
    "hip_velocity",
    "vertical_reference",
    "fore_aft_reference",
    "vertical_other",
    "fore_aft_other",
];

/// The step trajectory's columns, in order.
pub const STEP_COLUMNS: [&str; 8] = [
    "t",
    "phase",
    "hip_x",
    "hip_velocity",
    "vertical_trailing",
    "fore_aft_trailing",
    "vertical_leading",
    "fore_aft_leading",
];

/// The units of a sweep's point figures, below `sweep`.
pub const SWEEP_UNITS: [(&str, &str); 12] = [
    ("points.speed_start", "m/s"),
    ("points.theta_rear_start", "rad"),
    ("points.theta_front_end", "rad"),
    ("points.foot_separation", "m"),
    ("points.step_duration", "s"),
    ("points.step_speed_mean", "m/s"),
    ("points.cadence", "steps/min"),
    ("points.dsp_fraction", "1"),
    ("points.work_positive", "J"),
    ("points.positive_per_metre", "J/m"),
    ("points.cost_of_transport", "1"),
    ("work_exponent", "1"),
];

/// The sweep table's columns, in order.
pub const SWEEP_COLUMNS: [&str; 16] = [
    "value",
    "status",
    "speed_start",
    "theta_rear_start",
    "theta_front_end",
    "foot_separation",
    "step_duration",
    "step_speed_mean",
    "cadence",
    "dsp_fraction",
    "work_positive",
    "positive_per_metre",
    "cost_of_transport",
    "feasible",
    "iterations",
    "error",
];

#[cfg(any(feature = "csv", feature = "arrow"))]
impl GaitSweepPoint {
    fn numbers(&self) -> [Option<f64>; 11] {
        [
            self.speed_start,
            self.theta_rear_start,
            self.theta_front_end,
            self.foot_separation,
            self.step_duration,
            self.step_speed_mean,
            self.cadence,
            self.dsp_fraction,
            self.work_positive,
            self.positive_per_metre,
            self.cost_of_transport,
        ]
    }
}

#[cfg(any(feature = "csv", feature = "arrow"))]
fn status_name(s: GaitPointStatus) -> &'static str {
    match s {
        GaitPointStatus::Ok => "ok",
        GaitPointStatus::Error => "error",
    }
}

/// The CSV form: the stride (periodic and subject forms), the step's trajectory (one step) or
/// the sweep's points, after the warnings as `#` lines.
#[cfg(feature = "csv")]
fn csv(response: &GaitResponse) -> String {
    use super::csv::{number, text_field};
    let mut out = super::csv::warning_lines(&response.warnings);
    let row = |out: &mut String, cells: Vec<String>| {
        out.push_str(&cells.join(","));
        out.push('\n');
    };
    if let Some(sweep) = &response.sweep {
        row(
            &mut out,
            SWEEP_COLUMNS.iter().map(|c| c.to_string()).collect(),
        );
        for p in &sweep.points {
            let mut cells = vec![number(p.value), status_name(p.status).to_string()];
            cells.extend(
                p.numbers()
                    .iter()
                    .map(|v| v.map(number).unwrap_or_default()),
            );
            cells.push(p.feasible.map(|b| b.to_string()).unwrap_or_default());
            cells.push(p.iterations.map(|i| i.to_string()).unwrap_or_default());
            cells.push(p.error.as_deref().map(text_field).unwrap_or_default());
            row(&mut out, cells);
        }
    } else if let Some(stride) = &response.stride {
        row(
            &mut out,
            STRIDE_COLUMNS.iter().map(|c| c.to_string()).collect(),
        );
        for i in 0..stride.t.len() {
            row(
                &mut out,
                vec![
                    number(stride.percent[i]),
                    number(stride.t[i]),
                    stride.step[i].to_string(),
                    stride.phase[i].name().to_string(),
                    number(stride.hip_x[i]),
                    number(stride.hip_velocity[i]),
                    number(stride.vertical_reference[i]),
                    number(stride.fore_aft_reference[i]),
                    number(stride.vertical_other[i]),
                    number(stride.fore_aft_other[i]),
                ],
            );
        }
    } else if let Some(step) = &response.step {
        let t = &step.trajectory;
        row(
            &mut out,
            STEP_COLUMNS.iter().map(|c| c.to_string()).collect(),
        );
        for i in 0..t.t.len() {
            row(
                &mut out,
                vec![
                    number(t.t[i]),
                    t.phase[i].name().to_string(),
                    number(t.hip_x[i]),
                    number(t.hip_velocity[i]),
                    number(t.vertical_trailing[i]),
                    number(t.fore_aft_trailing[i]),
                    number(t.vertical_leading[i]),
                    number(t.fore_aft_leading[i]),
                ],
            );
        }
    }
    out
}

/// The Arrow form: the CSV's table, the rest of the answer in the schema's metadata.
#[cfg(feature = "arrow")]
fn arrow(response: GaitResponse) -> Result<Vec<u8>, ApiError> {
    use super::arrow::{Metadata, field, numbers, stream};
    use arrow_array::{ArrayRef, BooleanArray, Float64Array, Int64Array, StringArray};
    use arrow_schema::DataType;
    use std::sync::Arc;

    let unit = |prefix: &str, name: &str| -> Option<String> {
        response
            .units
            .get(&format!("{prefix}.{name}"))
            .map(str::to_string)
    };
    let mut metadata = Metadata::new();
    metadata.json("form", &response.form)?;
    let mut fields = Vec::new();
    let mut columns: Vec<ArrayRef> = Vec::new();
    let phases = |p: &[GaitPhase]| -> ArrayRef {
        Arc::new(StringArray::from(
            p.iter().map(|x| x.name()).collect::<Vec<_>>(),
        ))
    };
    if let Some(sweep) = &response.sweep {
        metadata
            .json("sweep.curve", &sweep.curve)?
            .json("sweep.varied", &sweep.varied)?
            .json("sweep.work_exponent", &sweep.work_exponent)?;
        let pts = &sweep.points;
        fields.push(field("value", DataType::Float64, false, None));
        columns.push(numbers(pts.iter().map(|p| p.value).collect()));
        fields.push(field("status", DataType::Utf8, false, None));
        columns.push(Arc::new(StringArray::from(
            pts.iter()
                .map(|p| status_name(p.status))
                .collect::<Vec<_>>(),
        )));
        for (k, name) in SWEEP_COLUMNS[2..13].iter().enumerate() {
            let u = unit("sweep.points", name);
            fields.push(field(name, DataType::Float64, true, u.as_deref()));
            columns.push(Arc::new(Float64Array::from(
                pts.iter().map(|p| p.numbers()[k]).collect::<Vec<_>>(),
            )));
        }
        fields.push(field("feasible", DataType::Boolean, true, None));
        columns.push(Arc::new(BooleanArray::from(
            pts.iter().map(|p| p.feasible).collect::<Vec<_>>(),
        )));
        fields.push(field("iterations", DataType::Int64, true, None));
        columns.push(Arc::new(Int64Array::from(
            pts.iter()
                .map(|p| p.iterations.map(|i| i as i64))
                .collect::<Vec<_>>(),
        )));
        fields.push(field("error", DataType::Utf8, true, None));
        columns.push(Arc::new(StringArray::from(
            pts.iter().map(|p| p.error.clone()).collect::<Vec<_>>(),
        )));
    } else if let Some(stride) = response.stride.clone() {
        let f = |name: &str| {
            field(
                name,
                DataType::Float64,
                false,
                unit("stride", name).as_deref(),
            )
        };
        fields.extend([f("percent"), f("t")]);
        columns.push(numbers(stride.percent));
        columns.push(numbers(stride.t));
        fields.push(field("step", DataType::Int64, false, None));
        columns.push(Arc::new(Int64Array::from(
            stride.step.iter().map(|s| *s as i64).collect::<Vec<_>>(),
        )));
        fields.push(field("phase", DataType::Utf8, false, None));
        columns.push(phases(&stride.phase));
        for (name, values) in [
            ("hip_x", stride.hip_x),
            ("hip_velocity", stride.hip_velocity),
            ("vertical_reference", stride.vertical_reference),
            ("fore_aft_reference", stride.fore_aft_reference),
            ("vertical_other", stride.vertical_other),
            ("fore_aft_other", stride.fore_aft_other),
        ] {
            fields.push(f(name));
            columns.push(numbers(values));
        }
    } else if let Some(step) = &response.step {
        let t = step.trajectory.clone();
        let f = |name: &str| {
            let u = unit("step.trajectory", name).unwrap_or_else(|| "N".to_string());
            field(name, DataType::Float64, false, Some(&u))
        };
        fields.push(f("t"));
        columns.push(numbers(t.t));
        fields.push(field("phase", DataType::Utf8, false, None));
        columns.push(phases(&t.phase));
        for (name, values) in [
            ("hip_x", t.hip_x),
            ("hip_velocity", t.hip_velocity),
            ("vertical_trailing", t.vertical_trailing),
            ("fore_aft_trailing", t.fore_aft_trailing),
            ("vertical_leading", t.vertical_leading),
            ("fore_aft_leading", t.fore_aft_leading),
        ] {
            fields.push(f(name));
            columns.push(numbers(values));
        }
    }
    if let Some(step) = &response.step {
        let mut rest = step.clone();
        rest.trajectory = StepTrajectory::default();
        if response.stride.is_some() {
            metadata.json("step", step)?;
        } else {
            metadata.json(
                "step",
                &serde_json::json!({
                    "summary": rest.summary, "work": rest.work, "hand_overs": rest.hand_overs,
                    "constraints": rest.constraints,
                }),
            )?;
        }
    }
    if let Some(p) = &response.periodic {
        metadata.json("periodic", p)?;
    }
    if let Some(s) = &response.step_inputs {
        metadata.json("step_inputs", s)?;
    }
    metadata.common(
        &response.units,
        &response.warnings,
        &response.inputs,
        &response.meta,
    )?;
    stream(fields, metadata, columns)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(body: &str) -> Result<GaitResponse, ApiError> {
        PreparedGait::prepare(body.as_bytes())?.run(Deadline::default())
    }

    fn fields(e: ApiError) -> Vec<(String, String)> {
        match e {
            ApiError::Invalid(errors) => errors.into_iter().map(|f| (f.field, f.message)).collect(),
            other => panic!("{other:?}"),
        }
    }

    const REFERENCE: &str = r#""params": {"speed_start": 1.2, "foot_separation": 0.8, "hip_height": 0.9, "gravity": 9.81, "mass": 70, "theta_rear_start": -0.3141592653589793, "theta_front_end": 0.3141592653589793}"#;

    #[test]
    fn one_step_has_the_reference_figures_of_model_section_9() {
        let r = run(&format!("{{{REFERENCE}}}")).unwrap();
        assert_eq!(r.form, GaitForm::Step);
        let s = r.step.unwrap().summary;
        assert!((s.dsp_duration - 0.165875).abs() < 5e-7, "{s:?}");
        assert!((s.ssp_duration - 0.653098).abs() < 5e-7);
        assert!((s.step_speed_mean - 0.976833).abs() < 5e-7);
        assert!((s.cadence - 60.0 / s.step_duration).abs() < 1e-12);
        let origins = r.step_inputs.unwrap();
        let front = origins
            .iter()
            .find(|i| i.name == "front_force_end")
            .unwrap();
        assert_eq!(front.origin, InputOrigin::Default);
        assert!((front.value - 70.0 * 9.81 / (0.1 * std::f64::consts::PI).cos()).abs() < 1e-9);
        assert_eq!(r.units.get("step.summary.cadence"), Some("steps/min"));
    }

    #[test]
    fn the_periodic_rear_angle_at_1_2_m_s() {
        let r = run(&format!(
            r#"{{{REFERENCE}, "periodic": {{"solve_for": "theta_rear_start"}}}}"#
        ))
        .unwrap();
        let p = r.periodic.unwrap();
        assert_eq!(p.method, PeriodicMethod::NewtonBracketed);
        assert!((p.unknowns[0].value - -0.308_671_619_969_710).abs() < 1e-9);
        assert!(p.residuals.iter().all(|r| r.value.abs() <= 1e-10));
        let stride = r.stride.unwrap();
        assert_eq!(*stride.percent.last().unwrap(), 100.0);
        let solved = r
            .step_inputs
            .unwrap()
            .into_iter()
            .find(|i| i.name == "theta_rear_start")
            .unwrap();
        assert_eq!(solved.origin, InputOrigin::Solved);
        assert_eq!(
            r.inputs.periodic.unwrap().solve_for,
            SolveFor::Many(vec![GaitVariable::ThetaRearStart])
        );
    }

    #[test]
    fn a_front_force_other_than_constant_height_is_refused_by_name() {
        let e = run(r#"{"params": {"front_force_end": 700}}"#).unwrap_err();
        let f = fields(e);
        assert_eq!(f[0].0, "params.front_force_end");
        assert!(f[0].1.contains("constant_height"));
    }

    #[test]
    fn no_step_names_the_least_start_speed_that_passes() {
        let e = run(&format!(
            "{{{}}}",
            REFERENCE.replace("\"speed_start\": 1.2", "\"speed_start\": 0.6")
        ))
        .unwrap_err();
        let f = fields(e);
        assert_eq!(f[0].0, "params.speed_start");
        assert!(f[0].1.contains("speed_start above"), "{}", f[0].1);
    }

    #[test]
    fn dependent_targets_are_named_as_a_pair() {
        let e = run(&format!(
            r#"{{{REFERENCE}, "periodic": {{"solve_for": ["speed_start", "theta_rear_start", "theta_front_end"], "speed_mean": 1.2, "cadence": 100}}}}"#
        ))
        .unwrap_err();
        let f = fields(e);
        let names: Vec<&str> = f.iter().map(|x| x.0.as_str()).collect();
        assert_eq!(names, ["periodic.speed_mean", "periodic.cadence"], "{f:?}");
        assert!(f[0].1.contains("one condition"), "{}", f[0].1);
    }

    #[test]
    fn symmetric_angles_have_no_periodic_gait_and_the_answer_says_what_to_free() {
        let e = run(&format!(
            r#"{{{REFERENCE}, "periodic": {{"solve_for": "speed_start"}}}}"#
        ))
        .unwrap_err();
        let f = fields(e);
        assert_eq!(f[0].0, "periodic.solve_for");
        assert!(
            f[0].1.contains("closest point") && f[0].1.contains("free another input"),
            "{}",
            f[0].1
        );
    }

    #[test]
    fn a_subject_walks_at_its_speed_and_step_with_every_input_echoed() {
        let r = run(r#"{"subject": {"mass": 70, "hip_height": 0.9, "speed_mean": 1.3, "foot_separation": 0.7}}"#).unwrap();
        let s = r.step.unwrap().summary;
        assert!((s.step_speed_mean - 1.3).abs() <= 1e-10);
        assert!((s.dsp_fraction - 0.2).abs() <= 1e-10);
        let inputs = r.step_inputs.unwrap();
        let gravity = inputs.iter().find(|i| i.name == "gravity").unwrap();
        assert_eq!(
            (gravity.value, gravity.origin),
            (9.81, InputOrigin::Default)
        );
        assert!(gravity.rule.as_deref().unwrap().contains("Earth"));
        let canonical = r.inputs.subject.unwrap();
        assert_eq!(canonical.gravity, Some(9.81));
        assert!(r.inputs.params.is_none());
    }

    #[test]
    fn bad_subject_inputs_are_named_at_their_fields() {
        let e = run(r#"{"subject": {"mass": 0, "speed_mean": 1.3, "foot_separation": 0.7}}"#)
            .unwrap_err();
        let names: Vec<String> = fields(e).into_iter().map(|f| f.0).collect();
        assert_eq!(names, ["subject.hip_height"]);
        let e = run(r#"{"subject": {"mass": 0, "hip_height": 0.9, "speed_mean": 1.3, "foot_separation": 0.7}}"#)
            .unwrap_err();
        let names: Vec<String> = fields(e).into_iter().map(|f| f.0).collect();
        assert_eq!(names, ["subject.mass"]);
    }

    #[test]
    fn a_sweep_at_fixed_cadence_gives_work_as_the_square_of_step_length() {
        let r = run(&format!(
            r#"{{{REFERENCE}, "vary": {{"curve": "step_length_at_cadence", "cadence": 110, "values": [0.5, 0.6, 0.7, 0.8]}}, "samples_per_phase": 2}}"#
        ))
        .unwrap();
        let sweep = r.sweep.unwrap();
        assert!(sweep.points.iter().all(|p| p.status == GaitPointStatus::Ok));
        let k = sweep.work_exponent.unwrap();
        assert!((k - 2.0).abs() < 0.01, "{k}");
        let text = csv(&run(&format!(
            r#"{{{REFERENCE}, "vary": {{"curve": "step_length_at_cadence", "cadence": 110, "values": [0.5, 0.6]}}, "samples_per_phase": 2}}"#
        ))
        .unwrap());
        assert_eq!(text.lines().count(), 3);
        assert!(text.starts_with(&SWEEP_COLUMNS.join(",")));
    }

    #[test]
    fn unknown_names_are_refused_with_the_list() {
        let e = PreparedGait::prepare(br#"{"periodic": {"solve_for": ["mass"]}}"#).unwrap_err();
        let text = format!("{:?}", e);
        assert!(text.contains("periodic.solve_for"), "{text}");
        assert!(text.contains("theta_rear_start"), "{text}");
    }

    #[cfg(feature = "arrow")]
    #[test]
    fn the_arrow_form_is_the_stride_with_the_rest_as_metadata() {
        use crate::arrow::testing::read;
        let r = run(&format!(
            r#"{{{REFERENCE}, "periodic": {{"solve_for": "theta_rear_start"}}, "samples_per_phase": 5}}"#
        ))
        .unwrap();
        let rows = r.stride.as_ref().unwrap().t.len();
        let (schema, batches) = read(&arrow(r).unwrap());
        let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
        assert_eq!(names, STRIDE_COLUMNS);
        assert_eq!(batches[0].num_rows(), rows);
        assert!(schema.metadata().contains_key("periodic"));
    }
}
