//! The shooting search of docs/model.md §4: find the DSP durations `t_f` for which the rear leg arrives
//! at `θ_Rf` exactly at `t_f`.
//!
//! For a trial `t_f` the miss is `ε(t_f) = θ_R(t_f) − θ_Rf` (eq. 19). In the hip coordinate of
//! `model.rs` the same zeros and signs come from `x_f − x(t_f)`, which is what is root-found; the
//! residual is reported as ε in radians.
//!
//! Every trial is integrated by Taylor's method (`taylor.rs`).
//!
//! 1. **Scan.** Trial durations, geometrically spaced over `[duration_min, duration_max]`, give
//!    the *sign* of ε only. Most signs are proven in closed form by the linear-inverted-pendulum
//!    envelopes of the motion (`envelope.rs`); the others are integrated at a loose tolerance,
//!    each trial stopping as soon as its sign is decided: when the hip passes `x_f` moving forward
//!    (ε < 0 from then on, since coming back would mean turning back, itself a miss), or when the
//!    hip turns back short of it (ε > 0). The sign changes, so the brackets, are those of the
//!    plain scan. If no bracket holds a root, every point is integrated after all, so that the
//!    explanation is the plain scan's.
//! 2. **Converge.** Each sign change is a bracket. Newton's method on the variational equations
//!    (the sensitivity `∂x/∂t_f` integrated with the motion), safeguarded by bisection, converges
//!    inside it: from the envelopes' closed-form estimate, loose trials first, then trials at the
//!    requested tolerance, which step with the last loose trial's slope (chord steps) and so
//!    integrate the motion alone. The last trial's steps are kept; its quadratures (the work and
//!    fit integrals) are integrated on them, and it is the solution.
//!
//! A trial that turns the hip back (`θ̇_R` changes sign) or flattens the leg (`|θ_R|` reaches
//! `Model::hip_flat`) ends there; its miss is taken at that moment, which keeps ε continuous and of
//! the right sign, and a root at such a trial is not a DSP.

pub(crate) use super::trial::component;
pub use super::trial::{FULL, TrialEnd};
pub use crate::error::SolveError;

use super::envelope::Envelope;
use super::integrator::{IntegrationError, State};
use super::model::Model;
use super::roots::{Bracket, safeguarded_newton};
use super::taylor::{
    Accuracy, Propagation, QUADRATURES, Quadratures, Ramp, Segment, Watch, propagate,
};
use crate::params::Deadline;
use crate::params::Numerics;
use crate::text::{figure, number};

/// The continuous solution of one integration, step by step: each step's Taylor polynomials of
/// the motion, and the quadratures at each step's start (integrated within a step on demand).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DenseSolution {
    segments: Vec<Segment>,
    quadratures: Option<(Quadratures, Vec<[f64; QUADRATURES]>)>,
}

impl DenseSolution {
    /// The state at `t`, inside the integrated span (the quadratures zero if they were not
    /// integrated).
    pub fn eval(&self, t: f64) -> State<FULL> {
        let i = self.segment_at(t);
        let segment = &self.segments[i];
        let mut y = State::<FULL>::zeros();
        for (k, v) in segment.eval(t).into_iter().enumerate() {
            y[k] = v;
        }
        if let Some((quadratures, starts)) = &self.quadratures {
            let within = quadratures.over(segment, t);
            for k in 0..QUADRATURES {
                y[component::WORK_REAR + k] = starts[i][k] + within[k];
            }
        }
        y
    }

    /// The hip's position and velocity `(x, ẋ)` at `t`: all that the §5 quantities need.
    pub fn eval_motion(&self, t: f64) -> (f64, f64) {
        self.segments[self.segment_at(t)].eval_motion(t)
    }

    fn segment_at(&self, t: f64) -> usize {
        self.segments
            .partition_point(|s| s.t_end() < t)
            .min(self.segments.len() - 1)
    }

    /// The steps, in order.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Integrates the quadratures step by step up to `t_end`, the end of the trial; returns
    /// their values there.
    fn integrate(&mut self, quadratures: Quadratures, t_end: f64) -> [f64; QUADRATURES] {
        let mut starts = Vec::with_capacity(self.segments.len());
        let mut total = [0.0; QUADRATURES];
        for segment in &self.segments {
            starts.push(total);
            let step = quadratures.over(segment, segment.t_end().min(t_end));
            for (t, s) in total.iter_mut().zip(step) {
                *t += s;
            }
        }
        self.quadratures = Some((quadratures, starts));
        total
    }
}

/// The scan's view of one trial: the sign of ε and, if it crossed early, when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanPoint {
    /// The trial `t_f`, s.
    pub duration: f64,
    /// The sign of ε: +1 short of the target, −1 past it, 0 exactly on it; `None` if the trial
    /// failed.
    pub sign: Option<f64>,
    /// How it ended.
    pub end: TrialEnd,
    /// Whether the sign was proven by the closed-form pendulum envelopes (`envelope.rs`) instead
    /// of an integrated trial. `end` is then `Reached` for ε > 0, and `Crossed(t_f)` for ε < 0
    /// (the hip crosses `x_f` before `t_f`; when is not computed).
    pub bound: bool,
}

/// The scan's tolerances: looser than the user's, since only signs are read from it (and every
/// bracket is re-checked at the user's tolerance).
fn scan_accuracy(numerics: &Numerics) -> Accuracy {
    Accuracy::new(
        (numerics.rtol() * 1e4).min(1e-6).max(numerics.rtol()),
        (numerics.atol() * 1e4).min(1e-8).max(numerics.atol()),
    )
}

/// The user's tolerances.
fn fine_accuracy(numerics: &Numerics) -> Accuracy {
    Accuracy::new(numerics.rtol(), numerics.atol())
}

/// One scan trial: integrate `(x, ẋ)` until the sign of ε is decided.
pub(crate) fn scan_trial(model: &Model, numerics: &Numerics, duration: f64) -> ScanPoint {
    let x_end = model.hip_end;
    let result = propagate(
        model,
        &Ramp::new(model, duration),
        &scan_accuracy(numerics),
        false,
        Watch::Scan { x_end },
        None,
    );
    let (sign, end) = match result {
        Err(e) => (None, TrialEnd::Failed(e)),
        Ok(p) => {
            let sign = match p.end {
                TrialEnd::Crossed(_) => -1.0,
                TrialEnd::TurnedBack(_) => 1.0,
                _ => {
                    let miss = x_end - p.state[0];
                    if miss == 0.0 { 0.0 } else { miss.signum() }
                }
            };
            (Some(sign), p.end)
        }
    };
    ScanPoint {
        duration,
        sign,
        end,
        bound: false,
    }
}

/// One trial at the user's tolerance, with sensitivity and quadratures.
#[derive(Debug, Clone, PartialEq)]
pub struct FullTrial {
    /// The trial `t_f`, s.
    pub duration: f64,
    /// `x_f − x` at the end of the trial (at `t_f`, or where it stopped), m: the sign of ε.
    pub miss: f64,
    /// `d miss / d t_f`, m/s, for a trial that reached `t_f`: integrated (the sensitivity), or
    /// for a trial of the shooting's converging iteration the loose trial's, which it steps with.
    pub derivative: Option<f64>,
    /// How it ended.
    pub end: TrialEnd,
    /// The state where it ended (`SX`, `SV` zero where the sensitivity was not integrated).
    pub final_state: State<FULL>,
    /// The continuous solution.
    pub solution: DenseSolution,
    /// Taylor steps taken (each one expansion of the series to the trial's order).
    pub evaluations: usize,
}

/// The initial state of the full system.
pub(crate) fn full_start(model: &Model) -> State<FULL> {
    let mut y = State::<FULL>::zeros();
    y[component::X] = model.hip_start;
    y[component::V] = model.hip_velocity_start;
    y
}

/// A trial with sensitivity, its steps recorded: the miss and its derivative, and what it takes
/// to make it a [`FullTrial`] without integrating it again.
struct Trial {
    duration: f64,
    result: Result<Propagation, IntegrationError>,
    segments: Vec<Segment>,
    /// The slope used instead of the sensitivity, for a trial integrated without it.
    chord: Option<f64>,
}

impl Trial {
    /// Integrates the trial, with its sensitivity unless `chord` (then the miss's derivative is
    /// `chord` itself), recording its steps if asked.
    fn run(
        model: &Model,
        accuracy: &Accuracy,
        duration: f64,
        record: bool,
        chord: Option<f64>,
    ) -> Trial {
        let mut segments = Vec::with_capacity(if record { 8 } else { 0 });
        let result = propagate(
            model,
            &Ramp::new(model, duration),
            accuracy,
            chord.is_none(),
            Watch::Full {
                x_flat: model.hip_flat,
            },
            record.then_some(&mut segments),
        );
        Trial {
            duration,
            result,
            segments,
            chord,
        }
    }

    /// `x_f − x` where it ended, and its derivative for a trial that reached `t_f`.
    fn miss(&self, model: &Model) -> (f64, Option<f64>) {
        match &self.result {
            Ok(p) => (
                model.hip_end - p.state[0],
                matches!(p.end, TrialEnd::Reached)
                    .then(|| self.chord.unwrap_or(-(p.state[1] + p.state[2]))),
            ),
            Err(_) => (f64::NAN, None),
        }
    }

    /// The trial with its quadratures.
    fn into_full(self, model: &Model) -> FullTrial {
        use component::*;
        let (miss, derivative) = self.miss(model);
        let mut solution = DenseSolution {
            segments: self.segments,
            quadratures: None,
        };
        let (end, final_state, evaluations) = match self.result {
            Err(e) => (TrialEnd::Failed(e), full_start(model), 0),
            Ok(p) => {
                let quadratures = Quadratures::new(model, &Ramp::new(model, self.duration));
                let integrals = solution.integrate(quadratures, p.t);
                let mut state = State::<FULL>::zeros();
                state[X] = p.state[0];
                state[V] = p.state[1];
                state[SX] = p.state[2];
                state[SV] = p.state[3];
                for (k, v) in integrals.into_iter().enumerate() {
                    state[WORK_REAR + k] = v;
                }
                (p.end, state, p.steps)
            }
        };
        FullTrial {
            duration: self.duration,
            miss,
            derivative,
            end,
            final_state,
            solution,
            evaluations,
        }
    }
}

/// One full trial of `t_f = duration`, stopped early only by a turn-back or a flat leg.
pub fn full_trial(model: &Model, numerics: &Numerics, duration: f64) -> FullTrial {
    Trial::run(model, &fine_accuracy(numerics), duration, true, None).into_full(model)
}

/// The outcome of the search.
#[derive(Debug, Clone, PartialEq)]
pub struct Shooting {
    /// Every DSP duration found, ascending, s.
    pub roots: Vec<f64>,
    /// The trial at the smallest root: the solution.
    pub solution: FullTrial,
    /// `ε(t_f) = θ_R(t_f) − θ_Rf` at the solution, rad.
    pub residual: f64,
    /// Newton/bisection iterations spent on the smallest root.
    pub iterations: usize,
    /// The scan.
    pub scan: Vec<ScanPoint>,
}

/// The scan's trial durations: `count` points spaced geometrically from `min` to `max`.
pub(crate) fn scan_durations(numerics: &Numerics) -> impl Iterator<Item = f64> {
    let (lo, hi, n) = (
        numerics.duration_min(),
        numerics.duration_max(),
        numerics.scan_points(),
    );
    let ratio = (hi / lo).ln() / (n - 1) as f64;
    (0..n).map(move |i| {
        if i == n - 1 {
            hi
        } else {
            lo * (ratio * i as f64).exp()
        }
    })
}

/// Runs the search of docs/model.md §4.
pub fn shoot(
    model: &Model,
    numerics: &Numerics,
    deadline: Deadline,
) -> Result<Shooting, SolveError> {
    let p = &model.params;
    let min_separation = p.min_foot_separation();
    // The hip must move forward. Judged both on the inputs and on the displacement the motion
    // will use (`x_f − x_i`, rounded differently): at the limit the two can disagree by an ulp,
    // and a motion that does not move forward in its own arithmetic is no DSP either.
    if p.foot_separation() <= min_separation || model.hip_end <= model.hip_start {
        let (given, limit) = (p.foot_separation(), min_separation);
        // Four decimals say how far off the separation is, unless it is within them of the
        // limit: then every digit.
        let limit = if (given - limit).abs() < 1e-4 * limit.abs() {
            number(limit)
        } else {
            figure(limit)
        };
        return Err(SolveError::NoDsp(format!(
            "no DSP: foot_separation {} m is {} the {limit} m that these leg angles need \
             (theta_rear_start {} rad, theta_front_end {} rad, hip_height {} m): the hip must move \
             forward, so use foot_separation > hip_height (tan theta_front_end - tan theta_rear_start)",
            number(given),
            if given < min_separation {
                "below"
            } else {
                "not above"
            },
            number(p.theta_rear_start()),
            number(p.theta_front_end()),
            number(p.hip_height())
        )));
    }

    // The scan: durations whose sign the pendulum envelopes prove need no trial.
    let envelope = Envelope::new(model);
    let mut scan: Vec<ScanPoint> = scan_durations(numerics)
        .map(|duration| ScanPoint {
            duration,
            sign: None,
            end: TrialEnd::Reached,
            bound: false,
        })
        .collect();
    if let Some(e) = &envelope {
        prove(|d| e.decide(d), &mut scan);
    }
    for point in scan.iter_mut().filter(|s| !s.bound) {
        deadline.check()?;
        *point = scan_trial(model, numerics, point.duration);
    }
    let mut found = search(model, numerics, deadline, &scan, envelope.as_ref())?;
    if found.0.is_none() && scan.iter().any(|s| s.bound) {
        // No root: integrate every trial after all, so that the explanation (and any root that
        // only a loose trial's sign would show) is the plain scan's.
        for point in scan.iter_mut().filter(|s| s.bound) {
            deadline.check()?;
            *point = scan_trial(model, numerics, point.duration);
        }
        found = search(model, numerics, deadline, &scan, None)?;
    }
    let (best, roots) = found;
    let Some((solution, iterations)) = best else {
        return Err(SolveError::NoDsp(explain_no_root(model, numerics, &scan)));
    };
    let x_end = solution.final_state[component::X];
    let residual = (-x_end / p.hip_height()).atan() - p.theta_rear_end();
    Ok(Shooting {
        roots,
        solution,
        residual,
        iterations,
        scan,
    })
}

/// Marks the scan points whose sign the envelopes prove. A proof carries over along the scan: the
/// upper envelope at a shorter duration pulls harder at every instant, so it stays lower, over a
/// shorter span (ε > 0 at `d` proves it at every shorter duration); the lower envelope at a longer
/// duration pulls less, so it is ahead and faster at every instant, and reaches `x_f` moving
/// forward before the shorter one does (ε < 0 at `d` proves it at every longer one). So the last
/// proven ε > 0 and the first proven ε < 0 are found by bisection, and only the durations between
/// them are decided one by one: about half the closed forms of deciding each. `decide` is
/// [`Envelope::decide`].
fn prove(mut decide: impl FnMut(f64) -> Option<f64>, scan: &mut [ScanPoint]) {
    let mark = |point: &mut ScanPoint, sign: f64| {
        point.sign = Some(sign);
        point.end = if sign < 0.0 {
            TrialEnd::Crossed(point.duration)
        } else {
            TrialEnd::Reached
        };
        point.bound = true;
    };
    let n = scan.len();
    // The durations before `first` are proven ε > 0: bisection on "proven ε > 0", whose last
    // success is `first − 1` (a proven ε < 0 met on the way is kept).
    let (mut first, mut high) = (0, n);
    while first < high {
        let mid = first + (high - first) / 2;
        match decide(scan[mid].duration) {
            Some(sign) if sign > 0.0 => first = mid + 1,
            Some(sign) => {
                mark(&mut scan[mid], sign);
                high = mid;
            }
            None => high = mid,
        }
    }
    for point in &mut scan[..first] {
        mark(point, 1.0);
    }
    // The first duration after it proven ε < 0, bisecting on "proven ε < 0".
    let (mut low, mut high) = (first, n);
    while low < high {
        let mid = low + (high - low) / 2;
        let proven =
            scan[mid].bound || matches!(decide(scan[mid].duration), Some(sign) if sign < 0.0);
        if proven {
            high = mid;
        } else {
            low = mid + 1;
        }
    }
    for point in &mut scan[high..] {
        mark(point, -1.0);
    }
    // Between them, one by one.
    for point in &mut scan[first..high] {
        if let Some(sign) = decide(point.duration) {
            mark(point, sign);
        }
    }
}

/// The smallest root's trial (with its iterations) and every root, from the scan's brackets.
type Found = (Option<(FullTrial, usize)>, Vec<f64>);

/// Converges on every bracket of the scan.
fn search(
    model: &Model,
    numerics: &Numerics,
    deadline: Deadline,
    scan: &[ScanPoint],
    envelope: Option<&Envelope>,
) -> Result<Found, SolveError> {
    let mut roots = Vec::new();
    let mut best: Option<(FullTrial, usize)> = None;
    for pair in scan.windows(2) {
        let (lo, hi) = (pair[0], pair[1]);
        let (Some(s_lo), Some(s_hi)) = (lo.sign, hi.sign) else {
            continue;
        };
        // A sign change, or an exact hit on a scan point (confirmed at full tolerance below).
        if s_lo != 0.0 && s_lo * s_hi > 0.0 {
            continue;
        }
        if let Some((trial, iterations)) = converge(model, numerics, deadline, lo, hi, envelope)? {
            roots.push(trial.duration);
            if best.is_none() {
                best = Some((trial, iterations));
            }
        }
    }
    // Adjacent brackets can converge on one root; each is accurate to a fraction of rtol
    // (`converge`), so roots closer than that (or than 1e-9, relative) are one.
    let same = numerics.rtol().max(1e-9);
    roots.dedup_by(|a, b| (*a - *b).abs() <= same * b.abs());
    Ok((best, roots))
}

/// Converges on the root in a scan bracket at full tolerance; `None` if it does not hold up
/// (the sign change was the scan's loose tolerance, or the root is a trial that turned back).
fn converge(
    model: &Model,
    numerics: &Numerics,
    deadline: Deadline,
    lo: ScanPoint,
    hi: ScanPoint,
    envelope: Option<&Envelope>,
) -> Result<Option<(FullTrial, usize)>, SolveError> {
    let (Some(f_lo), Some(f_hi)) = (lo.sign, hi.sign) else {
        return Ok(None);
    };
    // Start from the envelopes' estimate, or where the longer trial crossed x_f.
    let estimate = envelope.and_then(|e| Some((e, e.estimate(lo.duration, hi.duration)?)));
    let start = estimate
        .map(|(_, e)| e.duration)
        .or(match hi.end {
            TrialEnd::Crossed(t) if t > lo.duration && t < hi.duration => Some(t),
            _ => None,
        })
        .unwrap_or((lo.duration * hi.duration).sqrt());
    let bracket = Bracket {
        lo: lo.duration,
        hi: hi.duration,
        f_lo,
        f_hi,
    };
    // Loose iterations first (cheap: a lower order), then the user's tolerance from the point
    // the last loose Newton step leads to: Newton converges quadratically, so two trials at the
    // user's tolerance usually finish it.
    let loose_accuracy = if estimate.is_some_and(|(_, e)| e.correction < 1e-3) {
        // The estimate is within about 1e-4: after the loose trial's Newton step, bent for the
        // slope's curvature, the loose trial's own error rather than the estimate's is most of
        // what the first fine trial inherits, and at a hundredth of it (two orders more) that
        // trial is often already within the tolerance (measured: 1e-3 is the best threshold for
        // the 2000-point sweep, 1.2 % fewer instructions than 1e-4, 4 % fewer than always).
        Accuracy::new(
            (numerics.rtol() * 1e2).min(1e-8).max(numerics.rtol()),
            (numerics.atol() * 1e2).min(1e-10).max(numerics.atol()),
        )
    } else {
        scan_accuracy(numerics)
    };
    let mut last_loose = None;
    let loose = safeguarded_newton(
        |d| {
            let trial = Trial::run(model, &loose_accuracy, d, false, None);
            let out = trial.miss(model);
            last_loose = Some((d, out));
            out
        },
        bracket,
        start,
        1e-3 * hi.duration,
        40,
    );
    // The trials at the user's tolerance step with the loose trial's slope (a chord step: the
    // slope's small error multiplies the already small error) and so skip the sensitivity. The
    // pendulum of the estimate says how the slope bends: the step from the loose trial is
    // corrected for it (to second order), and the chord's slope is bent to where that step leads,
    // near which every fine trial lies.
    let (start, chord) = match (loose, last_loose) {
        (Ok(r), Some((d, (miss, Some(slope))))) if d == r.x && slope != 0.0 => {
            let mut step = -miss / slope;
            let mut chord = slope;
            if let Some((envelope, estimate)) = &estimate {
                let ratio = envelope.slope(estimate, d + step) / envelope.slope(estimate, d);
                // The secant of the slope over the step: miss + slope (δ + (ratio − 1) δ / 2) = 0.
                let bent = -miss / (slope * (1.0 + 0.5 * (ratio - 1.0)));
                if ratio.is_finite() && (ratio - 1.0).abs() < 0.5 && bent.is_finite() {
                    step = bent;
                    chord = slope * ratio;
                }
            }
            let next = d + step;
            if next > lo.duration.min(hi.duration) && next < lo.duration.max(hi.duration) {
                (next, Some(chord))
            } else {
                (d, Some(slope))
            }
        }
        (Ok(r), _) => (r.x, None),
        (Err(_), _) => (start, None),
    };
    let mut last: Option<Trial> = None;
    let mut expired = false;
    // The accepted duration is within one (quadratically small) Newton step of the root; the
    // step is allowed a tenth of the relative tolerance.
    let xtol = (numerics.rtol() * 0.1).max(1e-15) * hi.duration;
    let fine = fine_accuracy(numerics);
    let root = safeguarded_newton(
        |d| {
            if deadline.expired() {
                // Stop the iteration: a zero ends it at once.
                expired = true;
                return (0.0, None);
            }
            let trial = Trial::run(model, &fine, d, true, chord);
            let out = trial.miss(model);
            last = Some(trial);
            out
        },
        bracket,
        start,
        xtol,
        100,
    );
    if expired {
        return Err(SolveError::DeadlineExceeded);
    }
    let Ok(root) = root else {
        return Ok(None);
    };
    let trial = match last {
        Some(t) if t.duration == root.x => t.into_full(model),
        _ => full_trial(model, numerics, root.x),
    };
    Ok(matches!(trial.end, TrialEnd::Reached).then_some((trial, root.iterations)))
}

/// Says why no duration in the search interval is a DSP, and what might give one; with a rear
/// leg that starts at a positive angle, that the sign is likely slipped.
fn explain_no_root(model: &Model, numerics: &Numerics, scan: &[ScanPoint]) -> String {
    let reason = why_no_root(model, numerics, scan);
    let start = model.params.theta_rear_start();
    if start > 0.0 {
        format!(
            "{reason}. theta_rear_start is {} rad, but the rear leg's angle at the start is \
             negative in this convention (the hip ahead of the rear foot, counter-clockwise \
             positive): {} rad was probably meant",
            number(start),
            number(-start)
        )
    } else {
        reason
    }
}

/// Why no duration in the search interval is a DSP, and what might give one.
fn why_no_root(model: &Model, numerics: &Numerics, scan: &[ScanPoint]) -> String {
    let p = &model.params;
    let (lo, hi) = (
        number(numerics.duration_min()),
        number(numerics.duration_max()),
    );
    let target = figure(p.theta_rear_end());
    let signs: Vec<f64> = scan.iter().filter_map(|s| s.sign).collect();
    if signs.is_empty() {
        return format!(
            "no DSP: every trial duration in [{lo}, {hi}] s failed to integrate; \
             check the inputs for extreme values"
        );
    }
    if signs.iter().all(|s| *s > 0.0) {
        let turned_back = scan
            .iter()
            .filter_map(|s| match s.end {
                TrialEnd::TurnedBack(t) => Some(t),
                _ => None,
            })
            .fold(None, |acc: Option<f64>, t| {
                Some(acc.map_or(t, |a| a.max(t)))
            });
        return match turned_back {
            Some(t) => format!(
                "no DSP: the hip stops and turns back (by t = {} s) before the rear leg reaches \
                 theta_rear_end = {target} rad, for every duration in [{lo}, {hi}] s: the front leg \
                 brakes too hard for this start; a lower front_force_end (now {} N), a higher \
                 speed_start (now {} m/s) or a shorter foot_separation (now {} m) may give a DSP",
                figure(t),
                figure(p.front_force_end()),
                figure(p.speed_start()),
                number(p.foot_separation())
            ),
            None => format!(
                "no DSP: even the longest trial, duration_max = {hi} s, ends before the rear leg \
                 reaches theta_rear_end = {target} rad; raise the numerics' duration_max"
            ),
        };
    }
    if signs.iter().all(|s| *s < 0.0) {
        return format!(
            "no DSP: the rear leg passes theta_rear_end = {target} rad sooner than the shortest \
             trial, duration_min = {lo} s; lower the numerics' duration_min"
        );
    }
    format!(
        "no DSP: ε(t_f) changes sign in [{lo}, {hi}] s only where the hip turns back or the \
         leg lies flat, so no trial ends exactly at theta_rear_end = {target} rad"
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{NumericsInput, Params, paper_input};

    fn paper() -> Model {
        Model::new(Params::parse(&paper_input()).unwrap())
    }

    #[test]
    fn the_papers_duration_is_found() {
        let s = shoot(&paper(), &Numerics::default(), Deadline::default()).unwrap();
        assert_eq!(s.roots.len(), 1, "{:?}", s.roots);
        assert!(
            (s.roots[0] - 0.118_163_751_7).abs() < 1e-9,
            "{}",
            s.roots[0]
        );
        assert!(s.residual.abs() < 1e-10, "{}", s.residual);
    }

    #[test]
    fn scan_signs_change_once_around_the_papers_root() {
        let model = paper();
        let scan: Vec<_> = scan_durations(&Numerics::default())
            .map(|d| scan_trial(&model, &Numerics::default(), d))
            .collect();
        let changes = scan
            .windows(2)
            .filter(|w| w[0].sign.unwrap() != w[1].sign.unwrap())
            .count();
        assert_eq!(changes, 1);
        assert_eq!(scan.first().unwrap().sign, Some(1.0));
        assert_eq!(scan.last().unwrap().sign, Some(-1.0));
    }

    #[test]
    fn the_sensitivity_matches_a_finite_difference() {
        let model = paper();
        let n = Numerics::parse(&NumericsInput {
            rtol: 1e-12,
            atol: 1e-14,
            ..NumericsInput::default()
        })
        .expect("valid settings");
        let d = 0.11;
        let h = 1e-5;
        let centre = full_trial(&model, &n, d);
        let fd =
            (full_trial(&model, &n, d + h).miss - full_trial(&model, &n, d - h).miss) / (2.0 * h);
        let analytic = centre.derivative.unwrap();
        assert!(
            (fd - analytic).abs() < 1e-6 * analytic.abs(),
            "{fd} vs {analytic}"
        );
    }

    #[test]
    fn a_too_short_step_is_refused_with_the_geometric_limit() {
        let mut input = paper_input();
        input.foot_separation = 0.6;
        let err = shoot(
            &Model::new(Params::parse(&input).unwrap()),
            &Numerics::default(),
            Deadline::default(),
        )
        .unwrap_err();
        assert!(
            err.to_string()
                .contains("foot_separation 0.6 m is below the 0.6498 m that these leg angles need"),
            "{err}"
        );
    }

    #[test]
    fn a_front_leg_that_brakes_too_hard_is_explained() {
        let mut input = paper_input();
        input.front_force_end = crate::params::FrontForceEnd::Newtons(1e6);
        input.theta_dot_rear_start = Some(-0.05);
        let err = shoot(
            &Model::new(Params::parse(&input).unwrap()),
            &Numerics::default(),
            Deadline::default(),
        )
        .unwrap_err();
        assert!(err.to_string().contains("turns back"), "{err}");
    }

    #[test]
    fn a_search_interval_that_starts_past_the_root_is_explained() {
        let n = Numerics::parse(&NumericsInput {
            duration_min: 0.5,
            ..NumericsInput::default()
        })
        .expect("valid settings");
        let err = shoot(&paper(), &n, Deadline::default()).unwrap_err();
        assert!(
            err.to_string().contains("lower the numerics' duration_min"),
            "{err}"
        );
    }

    #[test]
    fn a_search_interval_that_ends_before_the_root_is_explained() {
        let n = Numerics::parse(&NumericsInput {
            duration_max: 0.05,
            ..NumericsInput::default()
        })
        .expect("valid settings");
        let err = shoot(&paper(), &n, Deadline::default()).unwrap_err();
        assert!(
            err.to_string().contains("raise the numerics' duration_max"),
            "{err}"
        );
    }

    /// Unproven scan points at these durations.
    fn unproven(n: usize) -> Vec<ScanPoint> {
        (0..n)
            .map(|i| ScanPoint {
                duration: 0.01 * (i + 1) as f64,
                sign: None,
                end: TrialEnd::Reached,
                bound: false,
            })
            .collect()
    }

    /// `prove` marks exactly the points the envelopes decide, carried along the scan, and no
    /// other: in a scan whose middle the envelopes cannot decide (where the true ε may change
    /// sign more than once, so that a root lies there), a point marked there by mistake would
    /// hide the bracket of the smallest root and the search would return a later one. The proven
    /// ends are found by bisection: two of them, and the middle one by one, is all it decides.
    #[test]
    fn prove_marks_what_the_envelopes_decide_and_leaves_the_rest_to_the_trials() {
        // (points, proven ε > 0 below, proven ε < 0 from): a proof carries over (ε > 0 to
        // shorter durations, ε < 0 to longer ones), so what the envelopes decide is a prefix and
        // a suffix.
        for (n, plus, minus) in [
            (24, 5, 18),
            (24, 0, 24),
            (24, 24, 24),
            (24, 0, 0),
            (31, 9, 10),
            (40, 3, 35),
            (40, 17, 17),
            (2, 1, 1),
            (1, 0, 1),
        ] {
            let truth = |i: usize| -> Option<f64> {
                if i < plus {
                    Some(1.0)
                } else if i >= minus {
                    Some(-1.0)
                } else {
                    None
                }
            };
            let mut scan = unproven(n);
            let mut asked = Vec::new();
            prove(
                |d| {
                    let i = (d / 0.01).round() as usize - 1;
                    asked.push(i);
                    truth(i)
                },
                &mut scan,
            );
            for (i, point) in scan.iter().enumerate() {
                let case = format!("n {n}, + below {plus}, - from {minus}, point {i}");
                match truth(i) {
                    Some(sign) => {
                        assert!(point.bound, "{case}: not marked");
                        assert_eq!(point.sign, Some(sign), "{case}");
                        let end = if sign < 0.0 {
                            TrialEnd::Crossed(point.duration)
                        } else {
                            TrialEnd::Reached
                        };
                        assert_eq!(point.end, end, "{case}");
                    }
                    None => {
                        assert!(!point.bound, "{case}: marked");
                        assert_eq!(point.sign, None, "{case}");
                    }
                }
            }
            // Two bisections and the undecided middle, one by one.
            let log = (usize::BITS - n.leading_zeros()) as usize;
            assert!(
                asked.len() <= 2 * log + minus.saturating_sub(plus),
                "n {n}: {} decisions: {asked:?}",
                asked.len()
            );
        }
    }

    /// The shooting with the envelopes' proofs finds the same roots as the plain scan of every
    /// trial, over 60 random inputs (one without a DSP), and each proven sign is the integrated
    /// trial's.
    #[test]
    fn the_proven_scan_finds_the_roots_of_the_plain_one() {
        let mut state = 0x5eed_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut proven_points = 0;
        for _ in 0..60 {
            let mut input = paper_input();
            input.theta_rear_start = -0.1 - 0.5 * next();
            input.theta_front_end = 0.1 + 0.5 * next();
            input.foot_separation = (input.theta_front_end.tan() - input.theta_rear_start.tan())
                * (1.02 + 0.8 * next());
            input.theta_dot_rear_start = Some(-0.3 - 1.5 * next());
            input.front_force_end =
                crate::params::FrontForceEnd::Newtons(700.0 * (0.7 + 0.5 * next()));
            let Ok(params) = Params::parse(&input) else {
                continue;
            };
            let model = Model::new(params);
            let numerics = Numerics::default();
            let Some(envelope) = Envelope::new(&model) else {
                continue;
            };
            let mut scan: Vec<ScanPoint> = scan_durations(&numerics)
                .map(|duration| ScanPoint {
                    duration,
                    sign: None,
                    end: TrialEnd::Reached,
                    bound: false,
                })
                .collect();
            prove(|d| envelope.decide(d), &mut scan);
            let plain: Vec<ScanPoint> = scan_durations(&numerics)
                .map(|d| scan_trial(&model, &numerics, d))
                .collect();
            for (p, q) in scan.iter().zip(&plain) {
                if p.bound {
                    proven_points += 1;
                    assert_eq!(p.sign, q.sign, "{input:?} at {}", p.duration);
                }
            }
            let found = shoot(&model, &numerics, Deadline::default());
            let (best, roots) =
                search(&model, &numerics, Deadline::default(), &plain, None).unwrap();
            match found {
                Ok(s) => {
                    assert_eq!(s.roots.len(), roots.len(), "{input:?}");
                    for (a, b) in s.roots.iter().zip(&roots) {
                        assert!((a - b).abs() <= 1e-9 * b, "{input:?}: {a} vs {b}");
                    }
                    let plain = best.unwrap().0.duration;
                    assert!((s.solution.duration - plain).abs() <= 1e-9 * plain);
                }
                Err(_) => assert!(best.is_none(), "{input:?}: {roots:?}"),
            }
        }
        assert!(proven_points > 1000, "{proven_points} proven points");
    }
}
