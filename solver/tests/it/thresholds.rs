//! Every threshold a figure is judged against, exactly on it and a hair either side of it: the
//! unilateral contact and friction checks (judged to within the solve's accuracy,
//! `solver/src/dsp/tolerance.rs`), when the front leg counts for friction, the geometric limit of
//! a DSP, and a portrait that starts on its target. A figure that is on a threshold in the model
//! must be judged on it, whatever the sign of its rounding error.

use double_support_solver::params::{Force, FrontForceEnd, ParamsInput, paper_input};
use double_support_solver::phase_plane::{Forcing, Grid, Outcome, PortraitSpec, portrait};
use double_support_solver::solution::Leg;
use double_support_solver::{
    Deadline, Model, Numerics, Params, Solution, SolveError, SolveOptions, solve,
};
use proptest::prelude::*;

fn options() -> SolveOptions {
    SolveOptions {
        samples: 11,
        epsilon_curve: 0,
    }
}

fn solved(input: &ParamsInput) -> Result<Solution, SolveError> {
    let params = Params::parse(input).expect("valid inputs");
    solve(
        &params,
        &Numerics::default(),
        options(),
        Deadline::default(),
    )
}

fn paper_with(change: impl FnOnce(&mut ParamsInput)) -> Solution {
    let mut input = paper_input();
    change(&mut input);
    solved(&input).expect("a DSP")
}

/// No verdict shows a rounding error as a signed zero.
fn assert_clean(verdict: &str) {
    assert!(!verdict.contains("-0.0000"), "{verdict}");
    assert!(!verdict.contains("-0 "), "{verdict}");
}

#[test]
fn the_constant_height_case_is_feasible_with_the_rear_force_zero_at_the_end() {
    for mass in [70.0, 85.0] {
        let s = paper_with(|i| {
            i.mass = mass;
            i.front_force_end = FrontForceEnd::ConstantHeight;
        });
        let u = s.constraints.unilateral;
        assert_eq!(
            s.summary.force_rear_end.to_bits(),
            0.0f64.to_bits(),
            "{mass} kg"
        );
        assert_eq!(u.min_normal_force.to_bits(), 0.0f64.to_bits(), "{mass} kg");
        assert_eq!(u.margin.to_bits(), 0.0f64.to_bits());
        assert!(u.ok && s.constraints.feasible, "{}", s.constraints.verdict);
        assert_eq!(
            u.time, s.duration,
            "the least normal force is the one at t_f"
        );
        assert!(
            s.constraints.verdict.starts_with(
                "feasible: the rear leg never pulls (least normal force 0 N at t = 0.1184 s)"
            ),
            "{}",
            s.constraints.verdict
        );
        assert_clean(&s.constraints.verdict);
        // The tolerance is tied to the solve's accuracy: at the default rtol it is far below a
        // micronewton.
        assert!(u.tolerance > 0.0 && u.tolerance < 1e-6, "{}", u.tolerance);
    }
}

#[test]
fn the_unilateral_threshold_holds_on_it_and_within_the_tolerance_below_it() {
    let base = paper_with(|_| {});
    let least = base.constraints.unilateral.min_normal_force;
    let tolerance = base.constraints.unilateral.tolerance;
    assert!(least > 14.0 && tolerance > 0.0);
    // (threshold, holds, sign of the margin): the threshold does not change the motion, so the
    // least normal force is the same in every case.
    let cases = [
        (least, true, 0.0),
        (least + 0.5 * tolerance, true, 0.0),
        (least - 0.5 * tolerance, true, 0.0),
        (least + 0.99 * tolerance, true, 0.0),
        (least + 2.0 * tolerance, false, -1.0),
        (least - 2.0 * tolerance, true, 1.0),
    ];
    for (threshold, holds, sign) in cases {
        let s = paper_with(|i| i.min_normal_force = Force::Newtons(threshold));
        let u = s.constraints.unilateral;
        assert_eq!(u.min_normal_force, least);
        assert_eq!(
            u.ok, holds,
            "threshold {threshold}: {}",
            s.constraints.verdict
        );
        assert_eq!(s.constraints.feasible, holds);
        if sign == 0.0 {
            assert_eq!(
                u.margin.to_bits(),
                0.0f64.to_bits(),
                "threshold {threshold}"
            );
        } else {
            assert_eq!(
                u.margin.signum(),
                sign,
                "threshold {threshold}: {}",
                u.margin
            );
        }
        assert_clean(&s.constraints.verdict);
    }
}

#[test]
fn the_friction_threshold_holds_on_it_and_within_the_tolerance_above_it() {
    let base = paper_with(|_| {});
    let ratio = base.constraints.friction.max_ratio;
    let tolerance = base.constraints.friction.tolerance;
    assert!((ratio - 0.4751).abs() < 1e-4 && tolerance > 0.0);
    // (μ, holds, sign of the margin μ − ratio).
    let cases = [
        (ratio, true, 0.0),
        (ratio - 0.5 * tolerance, true, 0.0),
        (ratio + 0.5 * tolerance, true, 0.0),
        (ratio - 0.99 * tolerance, true, 0.0),
        (ratio - 2.0 * tolerance, false, -1.0),
        (ratio + 2.0 * tolerance, true, 1.0),
    ];
    for (mu, holds, sign) in cases {
        let s = paper_with(|i| i.friction_coefficient = mu);
        let f = s.constraints.friction;
        assert_eq!(f.max_ratio, ratio);
        assert_eq!(f.ok, holds, "μ = {mu}: {}", s.constraints.verdict);
        if sign == 0.0 {
            assert_eq!(f.margin.to_bits(), 0.0f64.to_bits(), "μ = {mu}");
        } else {
            assert_eq!(f.margin.signum(), sign, "μ = {mu}: {}", f.margin);
        }
        let word = if holds { " and μ = " } else { " but μ = " };
        assert!(
            s.constraints.verdict.contains(word),
            "{}",
            s.constraints.verdict
        );
    }
}

#[test]
fn the_front_leg_counts_for_friction_once_its_force_can_exceed_the_tolerance() {
    // With θ_Ri = −0.2 the front leg's |tan θ_Fi| (0.597) exceeds the rear leg's |tan θ_Rf|
    // (0.475), so the leg named says whether the front leg counted.
    let at = |force: f64| {
        paper_with(|i| {
            i.theta_rear_start = -0.2;
            i.front_force_end = FrontForceEnd::Newtons(force);
        })
    };
    let tolerance = at(0.0).constraints.unilateral.tolerance;
    for (force, counts) in [
        (0.0, false),
        (5e-324, false),
        (0.5 * tolerance, false),
        (0.99 * tolerance, false),
        (2.0 * tolerance, true),
        (720.4126, true),
    ] {
        let f = at(force).constraints.friction;
        let front = (0.8f64 - (0.2f64).tan()).abs();
        if counts {
            assert_eq!(f.leg, Leg::Front, "F_iSSP = {force}");
            assert!((f.max_ratio - front).abs() < 1e-9, "{}", f.max_ratio);
            assert_eq!(f.time, 0.0, "at touchdown");
        } else {
            assert_eq!(f.leg, Leg::Rear, "F_iSSP = {force}");
            assert!(f.max_ratio < front - 0.1);
        }
    }
}

#[test]
fn a_tie_between_the_legs_within_the_tolerance_names_the_rear_leg() {
    // The paper's angles are symmetric: |tan θ_Fi| = |tan θ_Rf| in the model.
    let f = paper_with(|_| {}).constraints.friction;
    assert_eq!(f.leg, Leg::Rear);
}

#[test]
fn the_hip_must_move_forward_at_the_geometric_limit_and_an_ulp_either_side() {
    let params = Params::parse(&paper_input()).unwrap();
    let limit = params.min_foot_separation();
    for (separation, below) in [
        (limit, false),
        (limit.next_down(), true),
        (limit.next_down().next_down(), true),
    ] {
        let message = match solved(&ParamsInput {
            foot_separation: separation,
            ..paper_input()
        }) {
            Err(SolveError::NoDsp(m)) => m,
            other => panic!("{separation}: {other:?}"),
        };
        assert!(message.contains("the hip must move forward"), "{message}");
        let word = if below { "is below" } else { "is not above" };
        assert!(
            message.contains(&format!("foot_separation {separation} m {word} the")),
            "{message}"
        );
        // At the limit the limit is written in full, not rounded to what it is compared with.
        assert!(message.contains(&format!("the {limit} m")), "{message}");
    }
    // An ulp above, the hip moves forward by about 1e-16 m: no DSP within the search (it would
    // last less than duration_min), or one; never a panic, and never the geometric reason
    // unless the motion's own arithmetic has it not moving.
    for separation in [
        limit.next_up(),
        limit.next_up().next_up(),
        limit * (1.0 + 1e-12),
    ] {
        match solved(&ParamsInput {
            foot_separation: separation,
            ..paper_input()
        }) {
            Ok(s) => assert!(s.duration > 0.0),
            Err(SolveError::NoDsp(m)) => {
                let model = Model::new(
                    Params::parse(&ParamsInput {
                        foot_separation: separation,
                        ..paper_input()
                    })
                    .unwrap(),
                );
                if m.contains("the hip must move forward") {
                    assert!(model.hip_end <= model.hip_start, "{m}");
                    assert!(m.contains("is not above"), "{m}");
                } else {
                    assert!(m.contains("lower the numerics' duration_min"), "{m}");
                }
            }
            Err(e) => panic!("{separation}: {e:?}"),
        }
    }
}

#[test]
fn a_portrait_that_starts_on_its_target_reaches_it_at_once() {
    let model = Model::new(Params::parse(&paper_input()).unwrap());
    let target = model.params.theta_rear_end();
    let spec = |theta: f64| PortraitSpec {
        theta: Grid {
            min: theta,
            max: theta,
            steps: 1,
        },
        // Moving forward: θ_R decreases.
        theta_dot: Grid {
            min: -1.0,
            max: -1.0,
            steps: 1,
        },
        horizon: 1.0,
        forcing: Forcing::Unforced,
        fall_angle: 1.4,
        samples: 5,
        field_steps: 2,
        field_time: 0.0,
    };
    let run = |theta: f64| {
        portrait(
            &model,
            &spec(theta),
            &Numerics::default(),
            Deadline::default(),
        )
        .unwrap()
        .trajectories
        .remove(0)
    };
    let on = run(target);
    assert_eq!(on.outcome, Outcome::ReachesTarget);
    assert_eq!(on.end_time, 0.0);
    assert!(on.t.iter().all(|t| *t == 0.0));
    // Short of it (θ above the target), it gets there an instant later.
    let short = run(target + 1e-9);
    assert_eq!(short.outcome, Outcome::ReachesTarget);
    assert!(
        short.end_time > 0.0 && short.end_time < 1e-8,
        "{}",
        short.end_time
    );
    // Past it, it never does (it falls forward, or the horizon comes).
    let past = run(target - 1e-9);
    assert_ne!(past.outcome, Outcome::ReachesTarget);
    // An ulp either side: within rounding of the target, so at once or not at all.
    for theta in [target.next_up(), target.next_down()] {
        let t = run(theta);
        assert!(
            t.outcome != Outcome::ReachesTarget || t.end_time < 1e-12,
            "{theta}: {:?} at {}",
            t.outcome,
            t.end_time
        );
    }
}

/// Inputs whose rear force at the end is near zero: constant height, or a front force a hair
/// either side of it.
fn near_zero_end() -> impl Strategy<Value = ParamsInput> {
    (
        (1.05f64..1.6, -0.45f64..-0.15, 0.15f64..0.45),
        (40.0f64..120.0, 0.8f64..1.2),
        prop_oneof![
            Just(None),
            (-1e-9f64..1e-9).prop_map(Some),
            (-1e-6f64..1e-6).prop_map(Some)
        ],
    )
        .prop_map(|((factor, rear, front), (mass, y0), offset)| {
            let mut input = paper_input();
            input.foot_separation = crate::invariants::separation(y0, rear, front, factor);
            input.theta_rear_start = rear;
            input.theta_front_end = front;
            input.mass = mass;
            input.hip_height = y0;
            input.front_force_end = match offset {
                None => FrontForceEnd::ConstantHeight,
                Some(o) => FrontForceEnd::Newtons(mass * 10.0 / front.cos() * (1.0 + o)),
            };
            input
        })
}

proptest! {
    // At most a tenth of the cases without a DSP, or the property fails.
    #![proptest_config(ProptestConfig { cases: 32, max_global_rejects: 3, ..ProptestConfig::default() })]

    /// Near the edge the figures are judged by the tolerance: a rear force within it of zero is
    /// reported as zero and holds, one beyond it keeps its sign; no verdict shows `-0.0000`.
    #[test]
    fn figures_near_zero_are_judged_by_the_tolerance(input in near_zero_end()) {
        let s = solved(&input);
        prop_assume!(s.is_ok());
        let s = s.unwrap();
        let u = s.constraints.unilateral;
        let end = s.summary.force_rear_end;
        prop_assert!(end == 0.0 || end.abs() > u.tolerance, "{end} within {} but not 0", u.tolerance);
        prop_assert!(end.to_bits() != (-0.0f64).to_bits());
        prop_assert_eq!(u.ok, u.min_normal_force >= -u.tolerance);
        prop_assert_eq!(u.ok, u.margin >= 0.0);
        prop_assert!(u.margin == 0.0 || u.margin.abs() > u.tolerance);
        prop_assert!(!s.constraints.verdict.contains("-0.0000"), "{}", s.constraints.verdict);
        prop_assert!(!s.constraints.verdict.contains("-0 "), "{}", s.constraints.verdict);
    }
}
