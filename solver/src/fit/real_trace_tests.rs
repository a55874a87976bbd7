//! The real traces of docs/fit.md (GaitAnalysisToolKit 0.2.0, tests/data/NOTICE): event detection
//! against a count made by hand, the DSPs, the straight-line test and the fit.

use super::analysis::{Spread, SubjectSpec, analyse};
use super::events::{Detection, Gait};
use super::model_fit::FitChoice;
use super::trace::{Columns, Trace, TraceInput, TraceRules};
use crate::params::Deadline;

/// `tests/data/example_vertical_grf.csv`: time (s), one foot's vertical force (N), no header.
pub(crate) fn vertical_trace() -> (Vec<f64>, Vec<f64>) {
    include_str!("../../../tests/data/example_vertical_grf.csv")
        .lines()
        .map(|line| {
            let (t, f) = line.split_once(',').expect("two columns");
            (t.parse::<f64>().unwrap(), f.parse::<f64>().unwrap())
        })
        .unzip()
}

pub(crate) fn vertical_gait(threshold: f64) -> Gait {
    let (t, vertical) = vertical_trace();
    let trace = Trace::parse(
        TraceInput {
            t,
            columns: Columns::OneFoot {
                vertical,
                fore_aft: None,
            },
        },
        &TraceRules::default(),
    )
    .unwrap();
    Gait::measure(&trace, &Detection::with_threshold(threshold).unwrap()).unwrap()
}

/// `tests/data/rawdata.txt`: columns (the toolkit's `test.m` and `leg2d.m`): time (s); x, y (m) of
/// the right shoulder, greater trochanter, knee, lateral malleolus, heel and fifth metatarsal;
/// force plate 2's Fx, Fy (N, on the foot, x forward) and Mz (N m). Markers may be NaN.
pub(crate) struct Raw {
    pub t: Vec<f64>,
    pub rows: Vec<Vec<f64>>,
}

pub(crate) fn raw() -> Raw {
    let rows: Vec<Vec<f64>> = include_str!("../../../tests/data/rawdata.txt")
        .lines()
        .filter(|l| !l.starts_with('%') && !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|v| v.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    Raw {
        t: rows.iter().map(|r| r[0]).collect(),
        rows,
    }
}

impl Raw {
    /// Column `c` at time `t`, interpolated linearly between the nearest valid samples.
    pub fn at(&self, c: usize, t: f64) -> f64 {
        let valid: Vec<(f64, f64)> = self
            .t
            .iter()
            .zip(&self.rows)
            .filter(|(_, r)| r[c].is_finite())
            .map(|(&s, r)| (s, r[c]))
            .collect();
        let j = valid
            .partition_point(|&(s, _)| s <= t)
            .clamp(1, valid.len() - 1)
            - 1;
        let ((t0, v0), (t1, v1)) = (valid[j], valid[j + 1]);
        v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    }

    /// The right leg's angle from the vertical (docs/model.md §1: counter-clockwise, the hip at
    /// `foot + r (−sin θ, cos θ)`), trochanter (columns 3, 4) to malleolus (7, 8), at `t`.
    pub fn leg_angle(&self, t: f64) -> f64 {
        let (hip_x, hip_y) = (self.at(3, t), self.at(4, t));
        let (foot_x, foot_y) = (self.at(7, t), self.at(8, t));
        (foot_x - hip_x).atan2(hip_y - foot_y)
    }
}

fn spread(values: impl Iterator<Item = f64>) -> Spread {
    Spread::of(&values.collect::<Vec<_>>())
}

/// Upward crossings of `level` by consecutive samples: the plain count, no hysteresis.
fn plain_crossings(f: &[f64], level: f64) -> usize {
    f.windows(2)
        .filter(|w| w[0] < level && w[1] >= level)
        .count()
}

#[test]
fn the_vertical_trace_has_the_46_stances_counted_by_hand_at_every_threshold() {
    let (t, f) = vertical_trace();
    // By hand (the trace plotted, the samples read): it begins at the end of a stance (235 N
    // falling), then 46 stances, the last ending 0.5 s before the trace does. The first heel
    // strike lies between samples 48 (30 N) and 49 (111 N).
    assert!(f[0] > 200.0 && f[48] < 50.0 && f[49] > 50.0);
    // A plain count at 20 N finds 49 rises (three spurious); at 50 N the 46.
    assert_eq!(plain_crossings(&f, 20.0), 49);
    assert_eq!(plain_crossings(&f, 50.0), 46);
    for threshold in [20.0, 30.0, 50.0, 80.0] {
        let gait = vertical_gait(threshold);
        let foot = &gait.feet[0];
        assert_eq!(foot.heel_strikes().len(), 46, "{threshold} N");
        assert_eq!(foot.toe_offs().len(), 47, "{threshold} N");
        assert_eq!(foot.stances().len(), 46, "{threshold} N");
        assert_eq!(gait.dsps.len(), 45, "{threshold} N");
    }
    let first = vertical_gait(50.0).feet[0].heel_strikes()[0];
    assert!(t[48] < first && first < t[49]);
    // The swing's noise: below zero down to −22.9 N (990 samples), and up to 21.7 N inside the
    // swings (three samples after each toe-off to two before the next heel strike).
    let below: Vec<f64> = f.iter().copied().filter(|&v| v < 0.0).collect();
    assert_eq!(below.len(), 990);
    assert!((below.iter().copied().fold(0.0, f64::min) + 22.868259).abs() < 1e-9);
    let contacts = &vertical_gait(50.0).feet[0].contacts;
    let mut highest: f64 = 0.0;
    for w in contacts.windows(2) {
        let (off, on) = (w[0].toe_off.unwrap(), w[1].heel_strike.unwrap());
        let (a, b) = (
            t.partition_point(|&s| s < off) + 2,
            t.partition_point(|&s| s < on) - 2,
        );
        highest = f[a..b].iter().copied().fold(highest, f64::max);
    }
    assert!((highest - 21.716597).abs() < 1e-9, "{highest}");
}

#[test]
fn the_vertical_trace_s_stance_stride_and_dsp_durations() {
    let gait = vertical_gait(50.0);
    let foot = &gait.feet[0];
    let stance = spread(foot.stances().iter().map(|s| s.duration()));
    let stride = spread(foot.strides().into_iter());
    let dsp = spread(gait.dsps.iter().map(|d| d.duration));
    assert!((stride.mean - 1.2007).abs() < 1e-4, "{stride:?}");
    assert!((stance.mean - 0.7510).abs() < 1e-4, "{stance:?}");
    assert!((dsp.mean - 0.1501).abs() < 1e-4, "{dsp:?}");
    let swing = spread(foot.swings().into_iter());
    assert!((swing.mean - 0.4503).abs() < 1e-4, "{swing:?}");
    for (s, want) in [
        (stance, 0.0167),
        (stride, 0.0208),
        (swing, 0.0087),
        (dsp, 0.0082),
    ] {
        assert!((s.sd - want).abs() < 1e-4, "{s:?}");
    }
    for (threshold, want) in [(30.0, 0.1602), (80.0, 0.1383)] {
        let d = spread(vertical_gait(threshold).dsps.iter().map(|d| d.duration));
        assert!((d.mean - want).abs() < 1e-4, "{threshold}: {d:?}");
    }
    let stance_80 = spread(
        vertical_gait(80.0).feet[0]
            .stances()
            .iter()
            .map(|s| s.duration()),
    );
    assert!((stance_80.mean - 0.7392).abs() < 1e-4, "{stance_80:?}");
    // Each one-foot DSP is its stance less half its stride (the trace and its half-stride shift).
    let stances = foot.stances();
    for (k, d) in gait.dsps.iter().enumerate() {
        let stride_k = stances[k + 1].heel_strike - stances[k].heel_strike;
        assert!((d.duration - (stances[k].duration() - stride_k / 2.0)).abs() < 1e-12);
        assert_eq!(d.start, stances[k + 1].heel_strike);
    }
    // At 20 N the DSP is longer: the events move out along the force's slopes.
    let low = spread(vertical_gait(20.0).dsps.iter().map(|d| d.duration));
    assert!((low.mean - 0.1668).abs() < 1e-4, "{low:?}");
    // The body weight against a plain trapezoid sum between the first and last heel strikes'
    // nearest samples: 959.6 N (97.8 kg).
    let (t, f) = vertical_trace();
    let strikes = foot.heel_strikes();
    let (a, b) = (
        t.partition_point(|&s| s < strikes[0]),
        t.partition_point(|&s| s < strikes[45]),
    );
    let sum: f64 = (a..b)
        .map(|j| 0.5 * (f[j] + f[j + 1]) * (t[j + 1] - t[j]))
        .sum();
    let plain = 2.0 * sum / (t[b] - t[a]);
    assert!(
        (gait.body_weight - plain).abs() < 1e-3 * plain,
        "{} {plain}",
        gait.body_weight
    );
    assert!(
        (gait.body_weight - 959.6).abs() < 0.1,
        "{}",
        gait.body_weight
    );
}

/// The example trace's subject: the trace's body weight; its hip height and step length are not
/// in the trace's source: 0.92 m (the other recording's trochanter) and 0.6 m are assumptions
/// (docs/fit.md).
fn assumed_subject() -> SubjectSpec {
    SubjectSpec {
        mass: None,
        hip_height: 0.92,
        foot_separation: Some(0.6),
        speed_mean: None,
        gravity: 9.81,
    }
}

#[test]
fn the_dsps_fitted_in_parallel_are_those_fitted_one_by_one_and_a_passed_deadline_gives_none() {
    let gait = vertical_gait(50.0);
    let spec = assumed_subject();
    let analysis = analyse(&gait, &spec, None, &Deadline::default()).unwrap();
    assert_eq!(analysis.dsps.len(), gait.dsps.len());
    // Each DSP alone, in the trace's order, as `analyse` fits it (its choice and start).
    let one_by_one = super::analysis::one_dsp_for_tests(&gait, &analysis);
    assert_eq!(analysis.dsps, one_by_one);
    let passed = Deadline::after(std::time::Duration::ZERO);
    assert_eq!(
        analyse(&gait, &spec, None, &passed),
        Err(super::analysis::AnalyseError::DeadlineExceeded)
    );
}

#[test]
fn the_vertical_trace_s_rising_force_against_a_line_and_the_fitted_model() {
    let gait = vertical_gait(50.0);
    let spec = assumed_subject();
    let analysis = analyse(&gait, &spec, None, &Deadline::default()).unwrap();
    assert!(analysis.mass_from_trace && (analysis.subject.mass - 97.82).abs() < 0.01);
    let r2 = spread(analysis.dsps.iter().map(|d| d.vertical_line.r_squared));
    let worst = spread(analysis.dsps.iter().map(|d| d.vertical_line.max_deviation));
    assert!((r2.mean - 0.972).abs() < 1e-3, "{r2:?}");
    assert!((worst.mean - 0.085).abs() < 1e-3, "{worst:?}");
    // Where the largest deviation lies: a third of the way (the heel-strike transient) in 14,
    // at 0.6–0.8 in 12, at the end in 12.
    let count = |lo: f64, hi: f64| {
        analysis
            .dsps
            .iter()
            .filter(|d| (lo..hi).contains(&d.vertical_line.max_deviation_at))
            .count()
    };
    assert_eq!(
        (count(0.3, 0.4), count(0.6, 0.8), count(0.9, 1.01)),
        (14, 12, 12)
    );
    // The force along the front leg, the vertical over the fitted cos θ_F: the same verdict.
    let along = spread(
        analysis
            .dsps
            .iter()
            .map(|d| d.fit.as_ref().unwrap().front_force_line.r_squared),
    );
    assert!((along.mean - 0.970).abs() < 1e-3, "{along:?}");
    for d in &analysis.dsps {
        let fit = d.fit.as_ref().unwrap();
        // The model's DSP matches the measured one (to far better than 2 %).
        assert!(((fit.duration - fit.measured_duration) / fit.measured_duration).abs() < 1e-3);
        assert!(fit.vertical_rms < 0.14, "{}", fit.vertical_rms);
        // Two identified combinations of four: the other singular values are small.
        let s = fit.singular_values;
        assert!(s[2] < 1e-2 * s[0] && s[3] < 1e-4 * s[0], "{s:?}");
        let (u_angle, u_force) = (fit.uncertainties[0].unwrap(), fit.uncertainties[3].unwrap());
        assert!(u_angle < 0.003 && u_force < 100.0, "{u_angle} {u_force}");
        assert_eq!(fit.inputs.theta_front_end, -fit.inputs.theta_rear_start);
    }
    let rms = spread(
        analysis
            .dsps
            .iter()
            .map(|d| d.fit.as_ref().unwrap().vertical_rms),
    );
    assert!((rms.mean - 0.0614).abs() < 1e-3, "{rms:?}");
}

#[test]
fn rawdata_leg_angles_from_markers_against_the_fit_with_fore_aft_force() {
    let raw = raw();
    let fore_aft: Vec<f64> = raw.rows.iter().map(|r| r[13]).collect();
    let vertical: Vec<f64> = raw.rows.iter().map(|r| r[14]).collect();
    let trace = Trace::parse(
        TraceInput {
            t: raw.t.clone(),
            columns: Columns::OneFoot {
                vertical,
                fore_aft: Some(fore_aft),
            },
        },
        &TraceRules::default(),
    )
    .unwrap();
    let gait = Gait::measure(&trace, &Detection::default()).unwrap();
    let foot = &gait.feet[0];
    let strikes = foot.heel_strikes();
    let offs = foot.toe_offs();
    assert_eq!((strikes.len(), offs.len(), gait.dsps.len()), (3, 2, 2));
    for (got, want) in strikes.iter().zip([7.2104, 8.4147, 9.6028]) {
        assert!((got - want).abs() < 1e-4, "{got}");
    }
    // Leg angles, trochanter to malleolus: about 0.27–0.28 rad at heel strike, −0.435 at toe-off.
    for s in &strikes {
        assert!(
            (raw.leg_angle(*s) - 0.275).abs() < 0.01,
            "{}",
            raw.leg_angle(*s)
        );
    }
    for o in &offs {
        assert!(
            (raw.leg_angle(*o) + 0.435).abs() < 0.005,
            "{}",
            raw.leg_angle(*o)
        );
    }
    // The subject: 67.2 kg, the trochanter's mean height, the belt's speed from the malleolus
    // over mid-stance.
    let valid: Vec<f64> = raw
        .rows
        .iter()
        .map(|r| r[4])
        .filter(|v| v.is_finite())
        .collect();
    let hip_height = valid.iter().sum::<f64>() / valid.len() as f64;
    let s = foot.stances()[0];
    let (a, b) = (
        s.heel_strike + 0.25 * s.duration(),
        s.heel_strike + 0.75 * s.duration(),
    );
    let belt = -(raw.at(7, b) - raw.at(7, a)) / (b - a);
    assert!((belt - 0.936).abs() < 1e-3 && (hip_height - 0.9185).abs() < 1e-4);
    let spec = SubjectSpec {
        mass: Some(67.2),
        hip_height,
        foot_separation: None,
        speed_mean: Some(belt),
        gravity: 9.81,
    };
    let analysis = analyse(&gait, &spec, None, &Deadline::default()).unwrap();
    assert!((analysis.subject.foot_separation - 0.5598).abs() < 1e-4);
    for (k, d) in analysis.dsps.iter().enumerate() {
        let dsp = &gait.dsps[k];
        let fit = d.fit.as_ref().unwrap();
        assert!(d.vertical_line.r_squared > 0.99 && d.resultant_line.unwrap().r_squared > 0.99);
        assert!(((fit.duration - fit.measured_duration) / fit.measured_duration).abs() < 1e-3);
        assert!(fit.vertical_rms < 0.05 && fit.fore_aft_rms.unwrap() < 0.03);
        // The fitted angles against the markers: touchdown (this foot's heel strike), the end
        // (its angle when the DSP ends), the rear leg's start (this foot half a stride earlier)
        // and its end (this foot's toe-off, half a stride earlier).
        let pairs = [
            (fit.theta_front_start, raw.leg_angle(dsp.start)),
            (
                fit.inputs.theta_front_end,
                raw.leg_angle(dsp.start + dsp.duration),
            ),
            (
                fit.inputs.theta_rear_start,
                raw.leg_angle(dsp.start - analysis.stride.mean / 2.0),
            ),
            (fit.theta_rear_end, raw.leg_angle(offs[k])),
        ];
        for (fitted, marker) in pairs {
            assert!((fitted - marker).abs() < 0.05, "{fitted} {marker}");
        }
        // docs/fit.md's table.
        let table = [
            [0.264, 0.089, -0.327, -0.480],
            [0.255, 0.088, -0.335, -0.481],
        ][k];
        let markers = [
            [0.284, 0.116, -0.352, -0.434],
            [0.268, 0.106, -0.347, -0.437],
        ][k];
        for (j, (fitted, marker)) in pairs.iter().enumerate() {
            assert!((fitted - table[j]).abs() < 1e-3, "{k} {j}: {fitted}");
            assert!((marker - markers[j]).abs() < 1e-3, "{k} {j}: {marker}");
        }
        let rms = [(0.043, 0.025), (0.039, 0.025)][k];
        assert!(
            (fit.vertical_rms - rms.0).abs() < 1e-3
                && (fit.fore_aft_rms.unwrap() - rms.1).abs() < 1e-3
        );
    }
    // All four free, the start speed runs to zero: the hip then hardly moves, so the front
    // leg's angle hardly turns, like the measured force's direction; no walking DSP does that.
    let free = analyse(&gait, &spec, Some(FitChoice::ALL), &Deadline::default()).unwrap();
    for d in &free.dsps {
        assert!(d.fit.as_ref().unwrap().inputs.speed_start < 1e-3);
    }
    // The measured force's direction over the DSP's second half: −F_x / F_z = tan θ, 0.12–0.16
    // rad, while the trochanter–malleolus leg turns from 0.27 to 0.11 rad.
    for dsp in &gait.dsps {
        let fx = dsp.fore_aft.as_ref().unwrap();
        let half = dsp.times.len() / 2;
        for (z, x) in dsp.vertical[half..].iter().zip(&fx[half..]) {
            let angle = (-x / z).atan();
            assert!((0.12..0.16).contains(&angle), "{angle}");
        }
    }
}
