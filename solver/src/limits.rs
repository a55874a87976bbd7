//! The one table of the limits a request's fields are checked against, beside the table of
//! physical ranges (`params`): how many points, steps and samples a request may ask for
//! ([`Count`]), what one request may cost in total ([`Total`]), and the real-valued settings of a
//! phase portrait ([`PortraitSetting`]), each with its default. The service's validators and
//! their messages read it (`src/api`, which re-exports it as `api::limits`), and so do the OpenAPI
//! bounds, descriptions and defaults (`http::openapi`), the dashboard (through the spec), the fuzz
//! targets and the Python package; `tests/it/spec_ranges.rs` proves they agree. It lives in the
//! solver crate, which knows nothing of the wire, so that every reader shares it.

use std::f64::consts::FRAC_PI_2;

use crate::params::{Bound, DEFAULT_SCAN_POINTS, Range, SCAN_POINTS_RANGE};
use crate::params::{Field, Problem, ValidationErrors};

/// A whole-number field of a request: a count of points, steps or samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Count {
    /// `/solve` `samples`: points of the returned trajectory.
    SolveSamples,
    /// `/solve` `epsilon_curve`: points of the ε(t_f) curve.
    EpsilonCurve,
    /// `numerics.scan_points`: trial durations of the scan (the solver's own limit).
    ScanPoints,
    /// `/sweep` `vary[i].steps`: values of one axis given as `start`/`stop`/`steps`.
    SweepSteps,
    /// `/sweep` `samples`: points per trajectory, when trajectories are included.
    SweepSamples,
    /// `/phase-plane` `theta.steps` and `theta_dot.steps`: start values per side.
    GridSteps,
    /// `/phase-plane` `samples`: points per portrait trajectory.
    PortraitSamples,
    /// `/phase-plane` `field_steps`: arrows of the vector field per side.
    FieldSteps,
    /// `/sensitivity` `samples`: the base sample `N` of the Saltelli design.
    SobolSamples,
    /// `/sensitivity` `resamples`: bootstrap resamples for the intervals.
    Resamples,
    /// `/optimize` `starts`: the optimiser's starting points.
    OptimizeStarts,
    /// `/optimize` `max_evaluations`: solves, over all starts.
    OptimizeEvaluations,
    /// `/optimize` `samples`: points of the trajectory of the solution at the answer.
    OptimizeSamples,
    /// `/gait`'s `samples_per_phase`.
    GaitSamples,
}

impl Count {
    /// Every count.
    pub const ALL: [Count; 14] = [
        Count::SolveSamples,
        Count::EpsilonCurve,
        Count::ScanPoints,
        Count::SweepSteps,
        Count::SweepSamples,
        Count::GridSteps,
        Count::PortraitSamples,
        Count::FieldSteps,
        Count::SobolSamples,
        Count::Resamples,
        Count::OptimizeStarts,
        Count::OptimizeEvaluations,
        Count::OptimizeSamples,
        Count::GaitSamples,
    ];

    /// The least and the greatest value allowed.
    pub const fn range(self) -> (usize, usize) {
        match self {
            Count::SolveSamples | Count::SweepSamples => (2, 10_001),
            Count::EpsilonCurve => (0, 1_000),
            Count::ScanPoints => SCAN_POINTS_RANGE,
            Count::SweepSteps => (1, Total::SweepPoints.limit()),
            Count::GridSteps | Count::FieldSteps => (1, 64),
            Count::PortraitSamples => (2, 2_001),
            Count::SobolSamples => (8, crate::sobol::MAX_SAMPLES),
            Count::Resamples => (10, 10_000),
            Count::OptimizeStarts => (1, 32),
            Count::OptimizeEvaluations => (10, crate::optimize::MAX_EVALUATIONS),
            Count::OptimizeSamples => (2, 10_001),
            Count::GaitSamples => (2, 5_001),
        }
    }

    /// The value of a request that leaves it out (`None`: the field is required where it appears).
    pub const fn default_value(self) -> Option<usize> {
        match self {
            Count::SolveSamples | Count::SweepSamples => Some(201),
            Count::EpsilonCurve => Some(0),
            Count::ScanPoints => Some(DEFAULT_SCAN_POINTS),
            Count::SweepSteps | Count::GridSteps => None,
            Count::PortraitSamples => Some(101),
            Count::FieldSteps => Some(15),
            Count::SobolSamples => Some(1024),
            Count::Resamples => Some(100),
            Count::OptimizeStarts => Some(4),
            Count::OptimizeEvaluations => Some(2_000),
            Count::OptimizeSamples => Some(201),
            Count::GaitSamples => Some(51),
        }
    }

    /// What it counts, for documentation.
    pub const fn description(self) -> &'static str {
        match self {
            Count::SolveSamples => {
                "Points of the returned trajectory, evenly spaced over `[0, duration]`"
            }
            Count::EpsilonCurve => {
                "Points of the paper's ε(t_f) curve to return, evenly spaced from `duration_min` to `min(duration_max, 2 duration)`"
            }
            Count::ScanPoints => {
                "Trial durations in the scan for sign changes of ε, geometrically spaced"
            }
            Count::SweepSteps => "Number of values, evenly spaced, both ends included",
            Count::SweepSamples => "Points per trajectory, when `include_trajectories` is true",
            Count::GridSteps => "Number of start values, evenly spaced, both ends included",
            Count::PortraitSamples => "Points per trajectory",
            Count::FieldSteps => "Arrows of the vector field per side",
            Count::SobolSamples => {
                "Sobol: the base sample `N` of the Saltelli design (`N (d + 2)` solves; a power of two keeps the sequence balanced)"
            }
            Count::Resamples => "Sobol: bootstrap resamples for the 95 % intervals",
            Count::OptimizeStarts => {
                "Starting points: the base point, then Sobol points in the box"
            }
            Count::OptimizeEvaluations => {
                "Solves the optimiser may spend over all starts (at least 10 per start)"
            }
            Count::OptimizeSamples => "Points of the trajectory of the solution at the answer",
            Count::GaitSamples => {
                "Points of the step's trajectory in each phase (double and single support), evenly spaced in time, ends included"
            }
        }
    }

    /// Records a problem with `field` unless `value` is inside the range.
    pub fn check(self, errors: &mut ValidationErrors, field: Field, value: usize) {
        if let Some(problem) = self.problem(value) {
            errors.push(field, problem);
        }
    }

    /// What is wrong with `value` for this count, if anything ([`Problem::CountOutOfRange`]).
    pub fn problem(self, value: usize) -> Option<Problem> {
        let (low, high) = self.range();
        (!(low..=high).contains(&value)).then_some(Problem::CountOutOfRange { low, high, value })
    }

    /// The value given, or the default. A count without a default is a required field, always
    /// given; were it missing it would read as 0, which its check refuses.
    pub fn or_default(self, given: Option<usize>) -> usize {
        given.or(self.default_value()).unwrap_or(0)
    }
}

/// A limit on what one request may cost in total, which no single field sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Total {
    /// Points of one sweep grid (the product of the axes' lengths).
    SweepPoints,
    /// Trajectory samples of one sweep with trajectories (points × samples).
    SweepTrajectorySamples,
    /// Trajectories of one portrait (`theta.steps × theta_dot.steps`).
    Trajectories,
    /// Solves of one Sobol study, `N (d + 2)`.
    SobolEvaluations,
    /// Periodic gaits of one gait sweep (one per value varied).
    GaitSweepPoints,
}

impl Total {
    /// Every total.
    pub const ALL: [Total; 5] = [
        Total::SweepPoints,
        Total::SweepTrajectorySamples,
        Total::Trajectories,
        Total::SobolEvaluations,
        Total::GaitSweepPoints,
    ];

    /// The most allowed.
    pub const fn limit(self) -> usize {
        match self {
            Total::SweepPoints => 10_000,
            Total::SweepTrajectorySamples => 2_000_000,
            Total::Trajectories => 1_024,
            // 300,000 solves of up to 14 outputs: 34 MB of values, about 5 s on two cores.
            Total::SobolEvaluations => 300_000,
            // Each a periodic gait (a few to a few dozen DSP solves with their sensitivities).
            Total::GaitSweepPoints => 200,
        }
    }

    /// What it limits, for documentation.
    pub const fn description(self) -> &'static str {
        match self {
            Total::SweepPoints => "points of a sweep grid (the product of the axes' lengths)",
            Total::SweepTrajectorySamples => {
                "trajectory samples of a sweep with `include_trajectories` (points × samples)"
            }
            Total::Trajectories => "trajectories of a portrait (`theta.steps × theta_dot.steps`)",
            Total::SobolEvaluations => "solves of a Sobol study (`samples × (ranges + 2)`)",
            Total::GaitSweepPoints => "periodic gaits of a gait sweep (one per value varied)",
        }
    }
}

/// A real-valued setting of `/phase-plane`, or a bound on its start grids.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PortraitSetting {
    /// `horizon`: integration time per trajectory.
    Horizon,
    /// `fall_angle`: `|θ_R|` at which a trajectory falls.
    FallAngle,
    /// `theta.min`, `theta.max`: start angles; they must also lie inside `±fall_angle`.
    Theta,
    /// `theta_dot.min`, `theta_dot.max`: start rates.
    ThetaDot,
    /// `field_time`: when the field and nullclines are drawn; it must also be `<= horizon`.
    FieldTime,
}

impl PortraitSetting {
    /// Every setting.
    pub const ALL: [PortraitSetting; 5] = [
        PortraitSetting::Horizon,
        PortraitSetting::FallAngle,
        PortraitSetting::Theta,
        PortraitSetting::ThetaDot,
        PortraitSetting::FieldTime,
    ];

    /// The static range and unit, what the spec states. `Theta` and `FieldTime` are narrowed
    /// further by another field ([`Self::range_given`]); `Theta`'s static range is the widest
    /// `±fall_angle`.
    pub const fn range(self) -> Range {
        use Bound::{Closed, Open};
        match self {
            // Physical floors, not 0: a horizon of 5e-324 s or a fall angle of 5e-324 rad is
            // valid arithmetic and no portrait (the solver's durations have the same floor).
            PortraitSetting::Horizon => range(Closed(1e-6), Closed(30.0), "s"),
            PortraitSetting::FallAngle => range(Closed(0.01), Open(FRAC_PI_2), "rad"),
            PortraitSetting::Theta => {
                let high = PortraitSetting::FallAngle.range().high;
                let low = match high {
                    Open(v) => Open(-v),
                    Closed(v) => Closed(-v),
                };
                range(low, high, "rad")
            }
            PortraitSetting::ThetaDot => range(Closed(-50.0), Closed(50.0), "rad/s"),
            PortraitSetting::FieldTime => {
                range(Closed(0.0), PortraitSetting::Horizon.range().high, "s")
            }
        }
    }

    /// The range given the other fields: `Theta` strictly inside `±fall_angle`, `FieldTime` up
    /// to `horizon`, the others their static range.
    pub const fn range_given(self, fall_angle: f64, horizon: f64) -> Range {
        use Bound::{Closed, Open};
        match self {
            PortraitSetting::Theta => range(Open(-fall_angle), Open(fall_angle), "rad"),
            PortraitSetting::FieldTime => range(Closed(0.0), Closed(horizon), "s"),
            other => other.range(),
        }
    }

    /// The range a field is judged by when the fall angle and horizon given may themselves be
    /// refused: against a refused one, the start grid and the field time are judged by their
    /// static ranges, so that each problem is named once (the service and the Python package
    /// alike).
    pub fn range_judged(self, fall_angle: f64, horizon: f64) -> Range {
        let fall = if PortraitSetting::FallAngle.range().contains(fall_angle) {
            fall_angle
        } else {
            FALL_ANGLE.max(fall_angle.min(FRAC_PI_2))
        };
        let horizon = if PortraitSetting::Horizon.range().contains(horizon) {
            horizon
        } else {
            match PortraitSetting::Horizon.range().high {
                Bound::Open(v) | Bound::Closed(v) => v,
            }
        };
        self.range_given(fall, horizon)
    }

    /// The value of a request that leaves it out ([`HORIZON`], [`FALL_ANGLE`]; the grids' are
    /// [`THETA_GRID`] and [`THETA_DOT_GRID`]; `FieldTime`'s is decided after the base solve,
    /// [`Self::default_rule`]).
    pub const fn default_value(self) -> Option<f64> {
        match self {
            PortraitSetting::Horizon => Some(HORIZON),
            PortraitSetting::FallAngle => Some(FALL_ANGLE),
            PortraitSetting::Theta | PortraitSetting::ThetaDot | PortraitSetting::FieldTime => None,
        }
    }

    /// What it is, for documentation.
    pub const fn description(self) -> &'static str {
        match self {
            PortraitSetting::Horizon => "Integration time per trajectory",
            PortraitSetting::FallAngle => "`|θ_R|` at which a trajectory falls",
            PortraitSetting::Theta => "A start angle `θ_R(0)`",
            PortraitSetting::ThetaDot => "A start rate `θ̇_R(0)`",
            PortraitSetting::FieldTime => "Time at which the vector field and nullclines are drawn",
        }
    }

    /// What another field adds to the static range ([`Self::range_given`]), for documentation.
    pub const fn also(self) -> Option<&'static str> {
        match self {
            PortraitSetting::Theta => Some("strictly inside `±fall_angle`"),
            PortraitSetting::FieldTime => Some("at most `horizon`"),
            _ => None,
        }
    }

    /// How the default is chosen when it is not a number, for documentation (`FieldTime`: from
    /// the forcing, after the base solve; the service's `run` of `/phase-plane` applies it).
    pub const fn default_rule(self) -> Option<&'static str> {
        match self {
            PortraitSetting::FieldTime => {
                Some("0 for `forcing: none`, `min(t_f / 2, horizon)` for `ramp`")
            }
            _ => None,
        }
    }
}

const fn range(low: Bound, high: Bound, unit: &'static str) -> Range {
    Range { low, high, unit }
}

/// The horizon of a portrait that leaves `horizon` out, s.
pub const HORIZON: f64 = 1.0;

/// The fall angle of a portrait that leaves `fall_angle` out, rad.
pub const FALL_ANGLE: f64 = 1.4;

/// A default grid of start values: `steps` values from `min` to `max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridDefault {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values.
    pub steps: usize,
}

/// The start angles of a portrait that leaves `theta` out, rad.
pub const THETA_GRID: GridDefault = GridDefault {
    min: -0.6,
    max: 0.3,
    steps: 10,
};

/// The start rates of a portrait that leaves `theta_dot` out, rad/s.
pub const THETA_DOT_GRID: GridDefault = GridDefault {
    min: -3.0,
    max: 0.5,
    steps: 8,
};
