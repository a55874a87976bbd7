//! A measured gait against the model, whole (docs/fit.md): durations with their means and spreads,
//! each DSP's straight-line test (of the vertical force, and of the resultant where fore-aft
//! force is measured), and each DSP's fit with the choice of unknowns the data support.

use super::events::{Dsp, Gait};
use super::model_fit::{
    FitChoice, FitError, FitReport, MeasuredDsp, Subject, Tie, fit_dsp, start_from,
};
use super::ramp::{LineTest, line_test};
use crate::params::{Deadline, Field, Parameter, Problem, ValidationErrors};
use rayon::prelude::*;

/// Why [`analyse`] gave no analysis.
#[derive(Debug, Clone, PartialEq)]
pub enum AnalyseError {
    /// The subject's settings are out of range, or no step length can be had.
    Invalid(ValidationErrors),
    /// The deadline passed before every DSP was fitted.
    DeadlineExceeded,
}

/// What the caller says of the subject; what is not said comes from the trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubjectSpec {
    /// `m`, kg; `None`: the trace's body weight / `g`.
    pub mass: Option<f64>,
    /// `y0`, m (a vertical force trace does not give it).
    pub hip_height: f64,
    /// `L`, m; `None`: `speed_mean` × stride / 2.
    pub foot_separation: Option<f64>,
    /// The walking (treadmill) speed, m/s: gives `L` when it is not given, and the DSP's start
    /// speed where the data cannot identify it.
    pub speed_mean: Option<f64>,
    /// `g`, m/s².
    pub gravity: f64,
}

/// A mean and a sample standard deviation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (0 for one value).
    pub sd: f64,
    /// How many values.
    pub count: usize,
}

impl Spread {
    /// Of `values` (not empty).
    pub fn of(values: &[f64]) -> Spread {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sd = if values.len() > 1 {
            (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        Spread {
            mean,
            sd,
            count: values.len(),
        }
    }
}

/// One DSP's tests and fit.
#[derive(Debug, Clone, PartialEq)]
pub struct DspAnalysis {
    /// The rising foot's vertical force against a straight line.
    pub vertical_line: LineTest,
    /// The rising foot's resultant `√(F_z² + F_x²)` against a straight line, where fore-aft force
    /// is measured: the force along a massless leg.
    pub resultant_line: Option<LineTest>,
    /// The model fitted to it.
    pub fit: Result<FitReport, FitError>,
}

/// A whole trace's analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The subject used.
    pub subject: Subject,
    /// Whether the mass is the trace's estimate.
    pub mass_from_trace: bool,
    /// Whether the step length came from `speed_mean` × stride / 2.
    pub foot_separation_from_speed: bool,
    /// The start speed held where it is not fitted, m/s: `speed_mean`, or else `L / (stride / 2)`.
    pub speed_held: f64,
    /// The unknowns fitted.
    pub choice: FitChoice,
    /// Stances, s (every foot).
    pub stance: Spread,
    /// Strides, s.
    pub stride: Spread,
    /// Swings, s.
    pub swing: Spread,
    /// DSPs, s.
    pub dsp: Spread,
    /// Each DSP's tests and fit, in time order.
    pub dsps: Vec<DspAnalysis>,
}

/// The unknowns the data support (docs/fit.md). The start speed `V_i` is held (at `speed_mean`,
/// or `L / (stride / 2)`): left free it runs to zero on both real traces, where the hip hardly
/// moves and the front leg's angle hardly turns (the force's measured direction barely turns
/// through the DSP), which is no walking DSP. With fore-aft force, `F_x / F_z = −tan θ_F`
/// identifies the front leg's angle along the DSP, and `θ_Ri`, `θ_Ff`, `F_iSSP` are fitted; a
/// vertical force alone identifies two combinations (the Jacobian's other two singular values are
/// about 10⁻² and 10⁻⁵ of the largest on the real trace), so the angles are tied
/// (`θ_Ff = −θ_Ri`), leaving `θ_Ri` and `F_iSSP`.
pub fn default_choice(fore_aft: bool) -> FitChoice {
    if fore_aft {
        FitChoice {
            free: [true, false, true, true],
            tie: None,
        }
    } else {
        FitChoice {
            free: [true, false, false, true],
            tie: Some(Tie::SymmetricAngles),
        }
    }
}

/// Analyses `gait` for the subject of `spec`, fitting `choice` (or [`default_choice`]).
pub fn analyse(
    gait: &Gait,
    spec: &SubjectSpec,
    choice: Option<FitChoice>,
    deadline: &Deadline,
) -> Result<Analysis, AnalyseError> {
    let mut errors = ValidationErrors::default();
    let check = |errors: &mut ValidationErrors, p: Parameter, v: f64| {
        p.range().check(errors, Field::Param(p), v);
    };
    check(&mut errors, Parameter::Gravity, spec.gravity);
    check(&mut errors, Parameter::HipHeight, spec.hip_height);
    if let Some(m) = spec.mass {
        check(&mut errors, Parameter::Mass, m);
    }
    if let Some(l) = spec.foot_separation {
        check(&mut errors, Parameter::FootSeparation, l);
    }
    if let Some(v) = spec.speed_mean {
        check(&mut errors, Parameter::SpeedStart, v);
    }
    if spec.foot_separation.is_none() && spec.speed_mean.is_none() {
        errors.push(
            Field::Param(Parameter::FootSeparation),
            Problem::NoStepLength,
        );
    }
    if !errors.0.is_empty() {
        return Err(AnalyseError::Invalid(errors));
    }
    let strides: Vec<f64> = gait.feet.iter().flat_map(|f| f.strides()).collect();
    let stride = Spread::of(&strides);
    let foot_separation = spec
        .foot_separation
        .unwrap_or_else(|| spec.speed_mean.expect("checked") * stride.mean / 2.0);
    let subject = Subject {
        mass: spec.mass.unwrap_or(gait.body_weight / spec.gravity),
        hip_height: spec.hip_height,
        foot_separation,
        gravity: spec.gravity,
    };
    let body_weight = subject.mass * subject.gravity;
    let speed_held = spec
        .speed_mean
        .unwrap_or(foot_separation / (stride.mean / 2.0));
    let fore_aft = gait.dsps.first().is_some_and(|d| d.fore_aft.is_some());
    let choice = choice.unwrap_or_else(|| default_choice(fore_aft));
    // Each DSP's fit is independent of the others': in parallel on the solver's threads (an hour
    // at 1 kHz has thousands), in the trace's order, given up once the deadline has passed.
    let dsps = gait
        .dsps
        .par_iter()
        .map(|d| {
            (!deadline.expired()).then(|| analyse_dsp(d, &subject, body_weight, speed_held, choice))
        })
        .collect::<Option<Vec<_>>>()
        .ok_or(AnalyseError::DeadlineExceeded)?;
    let stances: Vec<f64> = gait
        .feet
        .iter()
        .flat_map(|f| f.stances())
        .map(|s| s.duration())
        .collect();
    let swings: Vec<f64> = gait.feet.iter().flat_map(|f| f.swings()).collect();
    let durations: Vec<f64> = gait.dsps.iter().map(|d| d.duration).collect();
    Ok(Analysis {
        subject,
        mass_from_trace: spec.mass.is_none(),
        foot_separation_from_speed: spec.foot_separation.is_none(),
        speed_held,
        choice,
        stance: Spread::of(&stances),
        stride,
        swing: Spread::of(&swings),
        dsp: Spread::of(&durations),
        dsps,
    })
}

/// Each DSP of `gait` fitted one after the other, with what `analysis` fitted them with: the
/// sequential reference for the parallel pass of [`analyse`].
#[cfg(test)]
pub(crate) fn one_dsp_for_tests(gait: &Gait, analysis: &Analysis) -> Vec<DspAnalysis> {
    let subject = &analysis.subject;
    let body_weight = subject.mass * subject.gravity;
    gait.dsps
        .iter()
        .map(|d| {
            analyse_dsp(
                d,
                subject,
                body_weight,
                analysis.speed_held,
                analysis.choice,
            )
        })
        .collect()
}

fn analyse_dsp(
    d: &Dsp,
    subject: &Subject,
    body_weight: f64,
    speed: f64,
    choice: FitChoice,
) -> DspAnalysis {
    let vertical_line = line_test(&d.times, &d.vertical, d.duration, body_weight);
    let resultant_line = d.fore_aft.as_ref().map(|fx| {
        let resultant: Vec<f64> = d
            .vertical
            .iter()
            .zip(fx)
            .map(|(z, x)| z.hypot(*x))
            .collect();
        line_test(&d.times, &resultant, d.duration, body_weight)
    });
    let measured = MeasuredDsp {
        duration: d.duration,
        times: &d.times,
        vertical: &d.vertical,
        fore_aft: d.fore_aft.as_deref(),
        body_weight,
    };
    let start = start_from(subject, &measured, speed);
    DspAnalysis {
        vertical_line,
        resultant_line,
        fit: fit_dsp(subject, &measured, choice, start),
    }
}

/// The trace's noise: the standard deviation (about their mean) of the vertical forces sampled in
/// swing more than `margin` s from either event, pooled over the feet (`columns` in the order of
/// `feet`), N; `None` when no swing holds three such samples.
pub fn swing_noise(
    t: &[f64],
    columns: &[&[f64]],
    feet: &[super::events::FootEvents],
    margin: f64,
) -> Option<f64> {
    let mut values = Vec::new();
    for (foot, f) in feet.iter().zip(columns) {
        for w in foot.contacts.windows(2) {
            let (Some(off), Some(on)) = (w[0].toe_off, w[1].heel_strike) else {
                continue;
            };
            let (a, b) = (off + margin, on - margin);
            let start = t.partition_point(|&s| s <= a);
            let end = t.partition_point(|&s| s < b);
            if end > start {
                values.extend_from_slice(&f[start..end]);
            }
        }
    }
    (values.len() >= 3).then(|| Spread::of(&values).sd)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::events::{Contact, Foot, FootEvents};

    #[test]
    fn swing_noise_is_the_spread_of_the_swing_samples_only() {
        // Stance 0–1 s at 500 N, swing 1–2 s alternating ±3 N, stance 2–3 s: the swing's samples
        // 0.1 s clear of the events have sd 3·√(n/(n−1)) about their mean 0.
        let t: Vec<f64> = (0..300).map(|i| i as f64 * 0.01).collect();
        let f: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(i, &s)| {
                if (1.0..2.0).contains(&s) {
                    if i % 2 == 0 { 3.0 } else { -3.0 }
                } else {
                    500.0
                }
            })
            .collect();
        let feet = [FootEvents {
            foot: Foot::Only,
            contacts: vec![
                Contact {
                    heel_strike: None,
                    toe_off: Some(1.0),
                },
                Contact {
                    heel_strike: Some(2.0),
                    toe_off: None,
                },
            ],
        }];
        let sd = swing_noise(&t, &[&f], &feet, 0.1).unwrap();
        // Samples 111..=189 (t in (1.1, 1.9)): 79 of them, 40 at +3 (odd count starts at +3? i=111 is odd: −3).
        let n = 79.0_f64;
        let mean = -3.0 / n;
        let ss = 40.0 * (-3.0 - mean).powi(2) + 39.0 * (3.0 - mean).powi(2);
        assert!((sd - (ss / (n - 1.0)).sqrt()).abs() < 1e-12, "{sd}");
        assert!(swing_noise(&t, &[&f], &feet, 0.6).is_none());
    }
}
