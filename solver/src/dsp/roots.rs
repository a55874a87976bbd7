//! Scalar root finding on a bracket: Brent's method (Brent, *Algorithms for Minimization without
//! Derivatives*, 1973, ch. 4), and a Newton iteration safeguarded by bisection for functions whose
//! derivative comes with the value.

/// A converged root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The abscissa.
    pub x: f64,
    /// The function's value there.
    pub fx: f64,
    /// Function evaluations spent, not counting the two end points supplied.
    pub iterations: usize,
}

/// Why no root came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum RootError {
    /// `f(a)` and `f(b)` have the same strict sign.
    #[error("the interval does not bracket a sign change")]
    NotBracketed,
    /// The iteration budget ran out.
    #[error("no convergence within the iteration budget")]
    NoConvergence,
}

/// Brent's method on `[a, b]`, given `fa = f(a)` and `fb = f(b)` of opposite signs (or one zero).
/// Stops when the bracket is narrower than `2 · xtol` (plus a few ulps) or `f` is exactly zero.
pub fn brent(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    xtol: f64,
    max_iterations: usize,
) -> Result<Root, RootError> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return Ok(Root {
            x: a,
            fx: fa,
            iterations: 0,
        });
    }
    if fb == 0.0 {
        return Ok(Root {
            x: b,
            fx: fb,
            iterations: 0,
        });
    }
    if fa.signum() == fb.signum() {
        return Err(RootError::NotBracketed);
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for iteration in 1..=max_iterations {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(Root {
                x: b,
                fx: fb,
                iterations: iteration - 1,
            });
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation, or the secant when only two points differ.
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let q0 = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * q0 * (q0 - r) - (b - a) * (r - 1.0));
                q = (q0 - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
    }
    Err(RootError::NoConvergence)
}

/// An interval and the function's values (or just their signs) at its ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    /// One end.
    pub lo: f64,
    /// The other end.
    pub hi: f64,
    /// `f(lo)`, or its sign.
    pub f_lo: f64,
    /// `f(hi)`, or its sign.
    pub f_hi: f64,
}

/// Newton's method kept inside the bracket `[lo, hi]` (with `f(lo)`, `f(hi)` of opposite signs):
/// a step that would leave the bracket, or that does not halve the bracket's uncertainty, is
/// replaced by bisection (Numerical Recipes' `rtsafe`). `f` returns the value and the derivative;
/// a `None` derivative forces a bisection. Converged when the next step, or the bracket, is below
/// `xtol`; the root returned is the last point evaluated.
pub fn safeguarded_newton(
    mut f: impl FnMut(f64) -> (f64, Option<f64>),
    bracket: Bracket,
    start: f64,
    xtol: f64,
    max_iterations: usize,
) -> Result<Root, RootError> {
    let Bracket { lo, hi, f_lo, f_hi } = bracket;
    if f_lo == 0.0 {
        return Ok(Root {
            x: lo,
            fx: 0.0,
            iterations: 0,
        });
    }
    if f_hi == 0.0 {
        return Ok(Root {
            x: hi,
            fx: 0.0,
            iterations: 0,
        });
    }
    if f_lo.signum() == f_hi.signum() {
        return Err(RootError::NotBracketed);
    }
    // Orient so that f(neg) < 0 < f(pos).
    let (mut neg, mut pos) = if f_lo < 0.0 { (lo, hi) } else { (hi, lo) };
    let mut x = start.clamp(lo.min(hi), lo.max(hi));
    let mut last_step = (hi - lo).abs();
    for iteration in 1..=max_iterations {
        let (fx, derivative) = f(x);
        if fx == 0.0 {
            return Ok(Root {
                x,
                fx,
                iterations: iteration,
            });
        }
        if fx < 0.0 {
            neg = x;
        } else {
            pos = x;
        }
        let newton = derivative
            .filter(|d| d.is_finite() && *d != 0.0)
            .map(|d| x - fx / d);
        // A Newton step below the tolerance ends it, even where it rounds to no step at all
        // (and so is not strictly inside the bracket that `x` itself now bounds).
        if newton.is_some_and(|next| (next - x).abs() <= xtol) {
            return Ok(Root {
                x,
                fx,
                iterations: iteration,
            });
        }
        let (low, high) = (neg.min(pos), neg.max(pos));
        let next = match newton {
            Some(next) if next > low && next < high && (next - x).abs() < 0.5 * last_step => next,
            _ => 0.5 * (neg + pos),
        };
        let step_size = (next - x).abs();
        // Converged: report the point just evaluated (the caller may keep what it computed
        // there), which is within one tiny step of the root.
        if step_size <= xtol || (high - low) <= xtol {
            return Ok(Root {
                x,
                fx,
                iterations: iteration,
            });
        }
        last_step = step_size;
        x = next;
    }
    Err(RootError::NoConvergence)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(x − 1)(x − 2)(x − 3)`: three simple roots.
    fn cubic(x: f64) -> f64 {
        (x - 1.0) * (x - 2.0) * (x - 3.0)
    }

    #[test]
    fn brent_finds_each_root_of_a_cubic() {
        for (a, b, root) in [(0.0, 1.5, 1.0), (1.5, 2.5, 2.0), (2.5, 10.0, 3.0)] {
            let r = brent(cubic, a, b, cubic(a), cubic(b), 1e-14, 100).unwrap();
            assert!((r.x - root).abs() < 1e-13, "{r:?} vs {root}");
        }
    }

    #[test]
    fn brent_finds_an_irrational_root_to_the_ulp() {
        let f = |x: f64| x * x - 2.0;
        let r = brent(f, 0.0, 2.0, f(0.0), f(2.0), 0.0, 200).unwrap();
        assert!((r.x - 2f64.sqrt()).abs() <= 4.0 * f64::EPSILON, "{r:?}");
    }

    #[test]
    fn brent_refuses_an_interval_without_a_sign_change() {
        assert_eq!(
            brent(cubic, 3.5, 4.0, cubic(3.5), cubic(4.0), 1e-12, 100),
            Err(RootError::NotBracketed)
        );
    }

    fn bracket(lo: f64, hi: f64) -> Bracket {
        Bracket {
            lo,
            hi,
            f_lo: cubic(lo),
            f_hi: cubic(hi),
        }
    }

    #[test]
    fn newton_converges_quadratically_on_a_cubic() {
        let f = |x: f64| (cubic(x), Some(3.0 * x * x - 12.0 * x + 11.0));
        let r = safeguarded_newton(f, bracket(2.5, 10.0), 3.2, 1e-14, 50).unwrap();
        assert!((r.x - 3.0).abs() < 1e-13, "{r:?}");
        assert!(r.iterations <= 7, "{r:?}");
    }

    /// At a point whose Newton step rounds to nothing, the iteration stops there rather than
    /// bisect what is left of the bracket.
    #[test]
    fn newton_stops_where_its_step_rounds_to_nothing() {
        let root = 1.030_891_848_116_891_f64;
        // A residual far below the ulp of x times the slope.
        let f = |x: f64| (if x == root { 1e-16 } else { x - root }, Some(1.0));
        let r = safeguarded_newton(
            f,
            Bracket {
                lo: 1.0,
                hi: 1.1,
                f_lo: -1.0,
                f_hi: 1.0,
            },
            root,
            1e-11,
            60,
        )
        .unwrap();
        assert_eq!((r.x, r.iterations), (root, 1), "{r:?}");
    }

    #[test]
    fn newton_without_derivatives_falls_back_to_bisection() {
        let f = |x: f64| (cubic(x), None);
        let r = safeguarded_newton(f, bracket(2.5, 10.0), 9.0, 1e-12, 200).unwrap();
        assert!((r.x - 3.0).abs() < 1e-11, "{r:?}");
    }

    #[test]
    fn newton_stays_in_its_bracket_when_the_tangent_points_away() {
        // At x = 1.9 the tangent of the cubic points past the bracket [1.5, 2.5].
        let f = |x: f64| (cubic(x), Some(3.0 * x * x - 12.0 * x + 11.0));
        let r = safeguarded_newton(f, bracket(1.5, 2.5), 2.45, 1e-14, 60).unwrap();
        assert!((r.x - 2.0).abs() < 1e-13, "{r:?}");
    }

    /// Evaluations of `brent` over the Alefeld–Potra–Shi set at `xtol` 1e-7 and 1e-15 (the
    /// reference's, as measured when this test was written).
    const BRENT_EVALUATIONS: usize = 3453;
    /// Evaluations of `safeguarded_newton` over the set's problems with a derivative, three
    /// starts each: with the derivative, and without it.
    const NEWTON_EVALUATIONS: (usize, usize) = (1509, 7938);
    /// SciPy's plain Newton iteration's evaluations over the starts it shares with
    /// `safeguarded_newton` (as `aps_reference.tsv` lists them), the starts, and the problems.
    const NEWTON_AGAINST_SCIPY: (usize, usize, usize) = (637, 120, 37);
    /// `brent`'s evaluations on the random brackets (the reference's, likewise).
    const BRENT_RANDOM_EVALUATIONS: usize = 92007;
    /// `brent`'s evaluations and SciPy's `brentq`'s over the set at both tolerances, and the
    /// problems where the two return the same root.
    const BRENT_AGAINST_SCIPY: (usize, usize, usize) = (3453, 3453, 181);

    /// Brent's `zero` as netlib's `zeroin.f` writes it (Brent 1973, ch. 4, the goto structure
    /// kept as a loop with labels in comments): the reference whose every evaluated abscissa
    /// `brent` must reproduce. Returns the abscissae evaluated after the two ends, and the root.
    fn zeroin(
        f: &dyn Fn(f64) -> f64,
        ax: f64,
        bx: f64,
        tol: f64,
        budget: usize,
    ) -> (Vec<f64>, f64) {
        let eps = f64::EPSILON;
        let (mut a, mut b) = (ax, bx);
        let (mut fa, mut fb) = (f(a), f(b));
        let mut evaluated = Vec::new();
        // 20: a new c.
        let (mut c, mut fc) = (a, fa);
        let mut d = b - a;
        let mut e = d;
        loop {
            // 30
            if fc.abs() < fb.abs() {
                a = b;
                b = c;
                c = a;
                fa = fb;
                fb = fc;
                fc = fa;
            }
            // 40: convergence test.
            let tol1 = 2.0 * eps * b.abs() + 0.5 * tol;
            let xm = 0.5 * (c - b);
            if xm.abs() <= tol1 || fb == 0.0 || evaluated.len() == budget {
                return (evaluated, b);
            }
            if e.abs() < tol1 || fa.abs() <= fb.abs() {
                // 70: bisection.
                d = xm;
                e = d;
            } else {
                let s = fb / fa;
                let (mut p, mut q);
                if a == c {
                    // Linear interpolation.
                    p = 2.0 * xm * s;
                    q = 1.0 - s;
                } else {
                    // 50: inverse quadratic interpolation.
                    let qq = fa / fc;
                    let r = fb / fc;
                    p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                    q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
                }
                // 60: adjust signs.
                if p > 0.0 {
                    q = -q;
                }
                p = p.abs();
                // Is interpolation acceptable?
                if 2.0 * p >= 3.0 * xm * q - (tol1 * q).abs() || p >= (0.5 * e * q).abs() {
                    d = xm;
                    e = d;
                } else {
                    e = d;
                    d = p / q;
                }
            }
            // 80: complete the step.
            a = b;
            fa = fb;
            if d.abs() > tol1 {
                b += d;
            } else {
                b += tol1.copysign(xm);
            }
            fb = f(b);
            evaluated.push(b);
            if fb * (fc / fc.abs()) > 0.0 {
                c = a;
                fc = fa;
                d = b - a;
                e = d;
            }
        }
    }

    /// Newton's method safeguarded by bisection as [`safeguarded_newton`]'s documentation states
    /// it, written again plainly: the reference for its evaluated abscissae.
    fn newton_reference(
        f: &dyn Fn(f64) -> (f64, Option<f64>),
        (lo, hi): (f64, f64),
        start: f64,
        xtol: f64,
    ) -> Vec<f64> {
        let mut evaluated = Vec::new();
        let (f_lo, f_hi) = (f(lo).0, f(hi).0);
        let (mut below, mut above) = if f_lo < 0.0 { (lo, hi) } else { (hi, lo) };
        let mut x = start.max(lo.min(hi)).min(lo.max(hi));
        let mut previous = (hi - lo).abs();
        assert!(f_lo * f_hi < 0.0);
        loop {
            evaluated.push(x);
            let (fx, slope) = f(x);
            if fx == 0.0 {
                return evaluated;
            }
            if fx < 0.0 {
                below = x;
            } else {
                above = x;
            }
            let newton = match slope {
                Some(s) if s.is_finite() && s != 0.0 => Some(x - fx / s),
                _ => None,
            };
            if let Some(n) = newton
                && (n - x).abs() <= xtol
            {
                return evaluated;
            }
            let inside = |n: f64| n > below.min(above) && n < below.max(above);
            let next = match newton {
                Some(n) if inside(n) && (n - x).abs() < previous / 2.0 => n,
                _ => (below + above) / 2.0,
            };
            if (next - x).abs() <= xtol || (below - above).abs() <= xtol {
                return evaluated;
            }
            previous = (next - x).abs();
            x = next;
        }
    }

    /// A problem of the Alefeld–Potra–Shi test set (Alefeld, Potra & Shi, "Algorithm 748",
    /// ACM TOMS 21, 1995, table I): the function, its derivative where it has a simple one, and
    /// the bracket.
    struct Problem {
        name: String,
        f: Box<dyn Fn(f64) -> f64>,
        df: Option<Box<dyn Fn(f64) -> f64>>,
        bracket: (f64, f64),
    }

    fn problem(
        name: String,
        f: impl Fn(f64) -> f64 + 'static,
        df: Option<Box<dyn Fn(f64) -> f64>>,
        bracket: (f64, f64),
    ) -> Problem {
        Problem {
            name,
            f: Box::new(f),
            df,
            bracket,
        }
    }

    /// The test set's problems 1–15 with the parameters of its table (a selection where the
    /// table has many; all of problem 15's).
    fn alefeld_potra_shi() -> Vec<Problem> {
        let mut set = Vec::new();
        set.push(problem(
            "1".into(),
            |x: f64| x.sin() - x / 2.0,
            Some(Box::new(|x: f64| x.cos() - 0.5)),
            (std::f64::consts::FRAC_PI_2, std::f64::consts::PI),
        ));
        for n in 1..=10 {
            let f = |x: f64| -> f64 {
                -2.0 * (1..=20)
                    .map(|i| {
                        let i = f64::from(i);
                        (2.0 * i - 5.0).powi(2) / (x - i * i).powi(3)
                    })
                    .sum::<f64>()
            };
            let df = |x: f64| -> f64 {
                6.0 * (1..=20)
                    .map(|i| {
                        let i = f64::from(i);
                        (2.0 * i - 5.0).powi(2) / (x - i * i).powi(4)
                    })
                    .sum::<f64>()
            };
            let n = f64::from(n);
            set.push(problem(
                format!("2, n = {n}"),
                f,
                Some(Box::new(df)),
                (n * n + 1e-9, (n + 1.0) * (n + 1.0) - 1e-9),
            ));
        }
        for (a, b) in [(-40.0, -1.0), (-100.0, -2.0), (-200.0, -3.0)] {
            set.push(problem(
                format!("3, a = {a}, b = {b}"),
                move |x: f64| a * x * (b * x).exp(),
                Some(Box::new(move |x: f64| a * (1.0 + b * x) * (b * x).exp())),
                (-9.0, 31.0),
            ));
        }
        for n in [4, 6, 8, 10, 12] {
            for (a, bracket) in [(0.2, (0.0, 5.0)), (1.0, (0.95, 4.05))] {
                set.push(problem(
                    format!("4, a = {a}, n = {n}"),
                    move |x: f64| x.powi(n) - a,
                    Some(Box::new(move |x: f64| f64::from(n) * x.powi(n - 1))),
                    bracket,
                ));
            }
        }
        set.push(problem(
            "5".into(),
            |x: f64| x.sin() - 0.5,
            Some(Box::new(|x: f64| x.cos())),
            (0.0, 1.5),
        ));
        for n in [1, 2, 3, 4, 5, 20, 40, 60, 80, 100] {
            let n = f64::from(n);
            set.push(problem(
                format!("6, n = {n}"),
                move |x: f64| 2.0 * x * (-n).exp() - 2.0 * (-n * x).exp() + 1.0,
                Some(Box::new(move |x: f64| {
                    2.0 * (-n).exp() + 2.0 * n * (-n * x).exp()
                })),
                (0.0, 1.0),
            ));
        }
        for n in [5.0f64, 10.0, 20.0] {
            set.push(problem(
                format!("7, n = {n}"),
                move |x: f64| (1.0 + (1.0 - n).powi(2)) * x - (1.0 - n * x).powi(2),
                Some(Box::new(move |x: f64| {
                    1.0 + (1.0 - n).powi(2) + 2.0 * n * (1.0 - n * x)
                })),
                (0.0, 1.0),
            ));
        }
        for n in [2, 5, 10, 15, 20] {
            set.push(problem(
                format!("8, n = {n}"),
                move |x: f64| x * x - (1.0 - x).powi(n),
                Some(Box::new(move |x: f64| {
                    2.0 * x + f64::from(n) * (1.0 - x).powi(n - 1)
                })),
                (0.0, 1.0),
            ));
        }
        for n in [1.0f64, 2.0, 4.0, 5.0, 8.0, 15.0, 20.0] {
            set.push(problem(
                format!("9, n = {n}"),
                move |x: f64| (1.0 + (1.0 - n).powi(4)) * x - (1.0 - n * x).powi(4),
                Some(Box::new(move |x: f64| {
                    1.0 + (1.0 - n).powi(4) + 4.0 * n * (1.0 - n * x).powi(3)
                })),
                (0.0, 1.0),
            ));
        }
        for n in [1, 5, 10, 15, 20] {
            let m = f64::from(n);
            set.push(problem(
                format!("10, n = {n}"),
                move |x: f64| (-m * x).exp() * (x - 1.0) + x.powi(n),
                Some(Box::new(move |x: f64| {
                    (-m * x).exp() * (1.0 - m * (x - 1.0)) + m * x.powi(n - 1)
                })),
                (0.0, 1.0),
            ));
        }
        for n in [2.0, 5.0, 15.0, 20.0] {
            set.push(problem(
                format!("11, n = {n}"),
                move |x: f64| (n * x - 1.0) / ((n - 1.0) * x),
                Some(Box::new(move |x: f64| 1.0 / ((n - 1.0) * x * x))),
                (0.01, 1.0),
            ));
        }
        for n in [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 13.0, 21.0, 33.0] {
            set.push(problem(
                format!("12, n = {n}"),
                move |x: f64| x.powf(1.0 / n) - n.powf(1.0 / n),
                Some(Box::new(move |x: f64| x.powf(1.0 / n - 1.0) / n)),
                (1.0, 100.0),
            ));
        }
        set.push(problem(
            "13".into(),
            |x: f64| {
                if x == 0.0 {
                    0.0
                } else {
                    x * (-1.0 / (x * x)).exp()
                }
            },
            None,
            (-1.0, 4.0),
        ));
        for n in [1.0, 5.0, 20.0, 40.0] {
            set.push(problem(
                format!("14, n = {n}"),
                move |x: f64| {
                    if x >= 0.0 {
                        n / 20.0 * (x / 1.5 + x.sin() - 1.0)
                    } else {
                        -n / 20.0
                    }
                },
                None,
                (-1e4, std::f64::consts::FRAC_PI_2),
            ));
        }
        for n in (20..=40).chain((100..=1000).step_by(100)) {
            let n = f64::from(n);
            set.push(problem(
                format!("15, n = {n}"),
                move |x: f64| {
                    if x < 0.0 {
                        -0.859
                    } else if x > 2e-3 / (1.0 + n) {
                        std::f64::consts::E - 1.859
                    } else {
                        ((n + 1.0) * x / 2.0 * 1000.0).exp() - 1.859
                    }
                },
                None,
                (-1e4, 1e-4),
            ));
        }
        set
    }

    /// A xorshift generator's next number in `[0, 1)`: the random problems below, fixed.
    fn uniform(state: &mut u64) -> f64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Brent's method evaluates exactly the reference `zeroin`'s abscissae on 5,000 random
    /// problems chosen for the paths the test set rarely takes: brackets symmetric about zero
    /// (where `b + a` and `b − a` differ most), ends given in either order, ends of equal
    /// magnitude, and functions with plateaus (a clipped line, a step), where consecutive values
    /// tie exactly; tolerances from 0 (to the ulp) to 1e-2 of the bracket.
    #[test]
    fn brent_evaluates_the_reference_zeroins_abscissae_on_random_brackets() {
        let mut state = 0x00b7_e470_u64;
        let mut evaluations = 0;
        for case in 0..5000 {
            let mut next = || uniform(&mut state);
            let root = 4.0 * next() - 2.0;
            let slope = 10f64.powf(4.0 * next() - 2.0);
            let shape = (9.0 * next()) as usize;
            let f = move |x: f64| -> f64 {
                let u = x - root;
                match shape {
                    0 => u * (1.0 + slope * u * u),
                    1 => u * u * u,
                    2 => (slope * u).tanh(),
                    3 => (slope * u).clamp(-1.0, 1.0),
                    4 => {
                        if u < 0.0 {
                            -1.0
                        } else {
                            1.0
                        }
                    }
                    5 => x.exp() - root.exp(),
                    // A kink at the root: the interpolations extrapolate across it.
                    6 => u * if u < 0.0 { 1.0 } else { slope },
                    // An infinite slope at the root.
                    7 => u.abs().powf(0.2).copysign(u),
                    _ => u * u.abs(),
                }
            };
            let width = 10f64.powf(4.0 * next() - 2.0);
            let (mut a, mut b) = match (4.0 * next()) as usize {
                // Symmetric about zero (where it holds the root).
                0 => (-(root.abs() + width), root.abs() + width),
                // Symmetric about the root: ends of equal magnitude for the odd shapes.
                1 => (root - width, root + width),
                _ => (root - width * next(), root + width * next()),
            };
            if next() < 0.3 {
                std::mem::swap(&mut a, &mut b);
            }
            let (fa, fb) = (f(a), f(b));
            if fa * fb >= 0.0 {
                continue;
            }
            let tol = [0.0, 1e-15, 1e-9, 1e-5, 1e-2, 1e-1][(6.0 * next()) as usize] * (b - a).abs();
            let mut seen = Vec::new();
            let r = brent(
                |x| {
                    seen.push(x);
                    f(x)
                },
                a,
                b,
                fa,
                fb,
                tol,
                400,
            )
            .unwrap_or_else(|e| panic!("case {case}: {e}"));
            let (reference, x) = zeroin(&f, a, b, tol, 400);
            assert_eq!(
                seen, reference,
                "case {case}: shape {shape}, [{a}, {b}], tol {tol}"
            );
            assert_eq!((r.x, r.iterations), (x, seen.len()), "case {case}");
            evaluations += seen.len();
        }
        eprintln!("brent: {evaluations} evaluations on the random brackets");
        assert_eq!(evaluations, BRENT_RANDOM_EVALUATIONS);
    }

    /// The line through `(x₀, y₀), (x₁, y₁), …` (increasing `x`), constant past its ends.
    fn polyline(points: &'static [(f64, f64)]) -> impl Fn(f64) -> f64 {
        move |x| {
            let i = points[1..]
                .iter()
                .position(|p| x <= p.0)
                .map_or(points.len() - 1, |i| i + 1);
            let ((x0, y0), (x1, y1)) = (points[i - 1], points[i]);
            y0 + (x - x0) / (x1 - x0) * (y1 - y0)
        }
    }

    /// An interpolation step exactly at its bound (`2p = min(3mq − |tol q|, |e q|)`, which these
    /// polylines reach with every number exact; a search of random dyadic polylines found them)
    /// is refused for a bisection, as in `zeroin` (`2p ≥ …` bisects): accepting it evaluates
    /// other points, and four more on the second polyline.
    #[test]
    fn brent_refuses_an_interpolation_step_exactly_at_its_bound() {
        for (points, root, evaluations) in [
            (&[(-2.5, 1.5), (-1.5, 1.5), (1.5, -3.0)][..], -0.5, 3),
            (&[(-3.5, 3.5), (-2.0, -1.0), (0.5, -2.5)][..], -7.0 / 3.0, 3),
        ] {
            let f = polyline(points);
            let (a, b) = (points[0].0, points[points.len() - 1].0);
            let mut seen = Vec::new();
            let r = brent(
                |x| {
                    seen.push(x);
                    f(x)
                },
                a,
                b,
                f(a),
                f(b),
                0.0,
                100,
            )
            .unwrap();
            assert_eq!(seen, zeroin(&f, a, b, 0.0, 100).0, "{points:?}");
            assert_eq!(seen.len(), evaluations, "{points:?}: {seen:?}");
            assert!(
                (r.x - root).abs() <= 4.0 * f64::EPSILON,
                "{points:?}: {r:?}"
            );
        }
    }

    /// SciPy's counts on the same set: `aps_reference.py` beside the file wrote them (its
    /// docstring says how, and what each column is).
    const SCIPY_REFERENCE: &str = include_str!("../../tests/data/aps_reference.tsv");

    /// The rows of [`SCIPY_REFERENCE`] of one kind (`brentq` or `newton`), split in fields.
    fn scipy_rows(kind: &str) -> Vec<Vec<&'static str>> {
        SCIPY_REFERENCE
            .lines()
            .filter(|line| !line.starts_with('#'))
            .map(|line| line.split('\t').collect::<Vec<_>>())
            .filter(|fields| fields[0] == kind)
            .collect()
    }

    fn number(field: &str) -> f64 {
        field
            .parse()
            .unwrap_or_else(|e| panic!("{field:?} in the reference: {e}"))
    }

    /// Brent's method spends, problem by problem of the Alefeld–Potra–Shi set (problems 1–15,
    /// 104 in all) at `xtol` 1e-7 and 1e-15, the evaluations SciPy's `brentq` spends (an
    /// implementation independent of this one and of the test's `zeroin`), with `rtol = 4 ε`,
    /// SciPy's own bound that makes its stopping width this one's bit for bit. The two differ
    /// in how they round the interpolation (SciPy writes the inverse quadratic step with divided
    /// differences) and stop at `<` where this one stops at `≤`, so where the root they return
    /// differs in its last bits the counts may differ by one; that is where they may.
    #[test]
    fn brent_spends_scipys_brentq_evaluations_on_the_alefeld_potra_shi_set() {
        let set = alefeld_potra_shi();
        let rows = scipy_rows("brentq");
        assert_eq!(rows.len(), 2 * set.len(), "a row per problem and tolerance");
        let (mut ours, mut theirs, mut same_root) = (0, 0, 0);
        for row in rows {
            let [_, name, xtol, evaluations, root] = row[..] else {
                panic!("{row:?}")
            };
            let p = set
                .iter()
                .find(|p| p.name == name)
                .unwrap_or_else(|| panic!("no problem {name:?}"));
            let (xtol, root) = (number(xtol), number(root));
            let evaluations: usize = evaluations.parse().unwrap();
            let (a, b) = p.bracket;
            let r = brent(&*p.f, a, b, (p.f)(a), (p.f)(b), xtol, 200).unwrap();
            assert_eq!(r.iterations, evaluations, "problem {name}, xtol {xtol}");
            if r.x == root {
                same_root += 1;
            } else {
                // Both within the tolerance of the root, or (problem 13, whose value underflows
                // to zero near it) both where the function is exactly zero.
                assert!(
                    (r.x - root).abs() <= 2.0 * xtol + 4.0 * f64::EPSILON * root.abs()
                        || ((p.f)(r.x), (p.f)(root)) == (0.0, 0.0),
                    "problem {name}, xtol {xtol}: {} against SciPy's {root}",
                    r.x
                );
            }
            ours += r.iterations;
            theirs += evaluations;
        }
        eprintln!("brent: {ours} evaluations, SciPy's brentq {theirs}; {same_root} same roots");
        assert_eq!((ours, theirs, same_root), BRENT_AGAINST_SCIPY);
    }

    /// Brent's method evaluates exactly the abscissae of the reference `zeroin`, problem by
    /// problem of the Alefeld–Potra–Shi set: its interpolation steps, their acceptance and the
    /// bisection fallback are each pinned (breaking any of them still finds the root, but by
    /// other, usually more, evaluations).
    #[test]
    fn brent_evaluates_the_reference_zeroins_abscissae_on_the_alefeld_potra_shi_set() {
        let mut total = 0;
        for tol in [1e-7, 1e-15] {
            for p in alefeld_potra_shi() {
                let (a, b) = p.bracket;
                let mut seen = Vec::new();
                let r = brent(
                    |x| {
                        seen.push(x);
                        (p.f)(x)
                    },
                    a,
                    b,
                    (p.f)(a),
                    (p.f)(b),
                    tol,
                    200,
                )
                .unwrap_or_else(|e| panic!("{}: {e}", p.name));
                let (reference, root) = zeroin(&*p.f, a, b, tol, 200);
                assert_eq!(seen, reference, "problem {}, tol {tol}", p.name);
                assert_eq!(
                    (r.x, r.iterations),
                    (root, seen.len()),
                    "problem {}",
                    p.name
                );
                assert!((p.f)(r.x).abs() <= (p.f)(a).abs().max((p.f)(b).abs()));
                total += seen.len();
            }
        }
        eprintln!("brent: {total} evaluations over the set at two tolerances");
        assert_eq!(total, BRENT_EVALUATIONS);
    }

    /// From the starts (a tenth, two tenths, … of the way into the bracket) where SciPy's plain
    /// `newton` never takes a step that the bisection safeguard would refuse, the safeguarded
    /// iteration is that plain one: it evaluates as many points as SciPy's, and its last is
    /// SciPy's last, bit for bit (SciPy's root is one step further, below the tolerance). A
    /// Newton step computed otherwise (its sign, its quotient), or a safeguard that fires where
    /// it should not, changes the count or the point.
    #[test]
    fn newton_spends_scipys_newton_evaluations_where_no_safeguard_is_needed() {
        let set = alefeld_potra_shi();
        let rows = scipy_rows("newton");
        let (mut evaluated, mut problems) = (0, std::collections::BTreeSet::new());
        for row in &rows {
            let [_, name, start, xtol, evaluations, last] = row[..] else {
                panic!("{row:?}")
            };
            let p = set
                .iter()
                .find(|p| p.name == name)
                .unwrap_or_else(|| panic!("no problem {name:?}"));
            let df = p.df.as_ref().expect("a derivative");
            let (lo, hi) = p.bracket;
            let (start, xtol, last) = (number(start), number(xtol), number(last));
            let bracket = Bracket {
                lo,
                hi,
                f_lo: (p.f)(lo),
                f_hi: (p.f)(hi),
            };
            let r = safeguarded_newton(|x| ((p.f)(x), Some(df(x))), bracket, start, xtol, 100)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(
                (r.iterations, r.x),
                (evaluations.parse().unwrap(), last),
                "problem {name}, from {start}"
            );
            evaluated += r.iterations;
            problems.insert(name);
        }
        eprintln!(
            "newton: {evaluated} evaluations from {} starts on {} problems",
            rows.len(),
            problems.len()
        );
        assert_eq!(
            (evaluated, rows.len(), problems.len()),
            NEWTON_AGAINST_SCIPY
        );
    }

    /// The safeguarded Newton iteration evaluates exactly the reference's abscissae on the
    /// problems of the set with a derivative, from three starts (an end, the middle, a tenth of
    /// the way in), with the derivative and without it (bisection only), and each converges.
    #[test]
    fn newton_evaluates_the_references_abscissae_on_the_alefeld_potra_shi_set() {
        let (mut with_slope, mut without) = (0, 0);
        for p in alefeld_potra_shi() {
            let Some(df) = &p.df else { continue };
            let (lo, hi) = p.bracket;
            for start in [lo, 0.5 * (lo + hi), lo + 0.1 * (hi - lo)] {
                for use_slope in [true, false] {
                    let g = |x: f64| ((p.f)(x), use_slope.then(|| df(x)));
                    let mut seen = Vec::new();
                    let bracket = Bracket {
                        lo,
                        hi,
                        f_lo: (p.f)(lo),
                        f_hi: (p.f)(hi),
                    };
                    let xtol = 1e-12 * (hi - lo).abs();
                    let r = safeguarded_newton(
                        |x| {
                            seen.push(x);
                            g(x)
                        },
                        bracket,
                        start,
                        xtol,
                        400,
                    )
                    .unwrap_or_else(|e| panic!("{}: {e}", p.name));
                    let reference = newton_reference(&g, (lo, hi), start, xtol);
                    assert_eq!(
                        seen, reference,
                        "problem {}, from {start}, slope {use_slope}",
                        p.name
                    );
                    assert_eq!((r.x, r.iterations), (*seen.last().unwrap(), seen.len()));
                    assert_eq!(r.fx, (p.f)(r.x));
                    *if use_slope {
                        &mut with_slope
                    } else {
                        &mut without
                    } += seen.len();
                }
            }
        }
        eprintln!("newton: {with_slope} evaluations with the derivative, {without} without");
        assert_eq!((with_slope, without), NEWTON_EVALUATIONS);
    }

    /// The first Newton step is held to half the bracket's width (then to half the step
    /// before): from the end of `[10, 11]` the exact step to the root of `x − 10.9` is 0.9, too
    /// long, so the reference bisects three times before it takes it. (A first bound of
    /// `|hi + lo|`, 21 here, would take it at once: the width, not the position, bounds it.)
    #[test]
    fn newton_holds_its_first_step_to_half_the_bracket() {
        let f = |x: f64| (x - 10.9, Some(1.0));
        let bracket = Bracket {
            lo: 10.0,
            hi: 11.0,
            f_lo: -0.9,
            f_hi: 0.1,
        };
        let mut seen = Vec::new();
        let r = safeguarded_newton(
            |x| {
                seen.push(x);
                f(x)
            },
            bracket,
            10.0,
            1e-12,
            50,
        )
        .unwrap();
        assert_eq!(seen, newton_reference(&f, (10.0, 11.0), 10.0, 1e-12));
        assert_eq!(&seen[..4], &[10.0, 10.5, 10.75, 10.875]);
        assert!((r.x - 10.9).abs() < 1e-12, "{r:?}");
    }

    /// A derivative that is zero, infinite or NaN is no derivative: the step is a bisection.
    /// (An infinite one taken as a slope would make a zero-length Newton step and stop at once,
    /// far from the root.)
    #[test]
    fn newton_bisects_where_the_derivative_is_zero_infinite_or_nan() {
        for bad in [0.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            let f = |x: f64| {
                (
                    cubic(x),
                    Some(if x == 9.0 {
                        bad
                    } else {
                        3.0 * x * x - 12.0 * x + 11.0
                    }),
                )
            };
            let mut seen = Vec::new();
            let r = safeguarded_newton(
                |x| {
                    seen.push(x);
                    f(x)
                },
                bracket(2.5, 10.0),
                9.0,
                1e-12,
                100,
            )
            .unwrap();
            assert_eq!(seen[1], 0.5 * (2.5 + 9.0), "{bad}: {seen:?}");
            assert!((r.x - 3.0).abs() < 1e-11, "{bad}: {r:?}");
        }
    }

    /// A Newton step that lands exactly on an end of the bracket (where the sign is known) is
    /// not taken: the step is a bisection. Here the tangent at the start points at `0`, or at
    /// `8`, exactly; taking it would spend an evaluation on that end.
    #[test]
    fn newton_does_not_step_onto_an_end_of_its_bracket() {
        for (root, start, slope, expected) in
            [(1.0, 2.0, 0.5, [2.0, 1.0]), (7.0, 6.0, 0.5, [6.0, 7.0])]
        {
            let f = move |x: f64| (x - root, Some(if x == start { slope } else { 1.0 }));
            let bracket = Bracket {
                lo: 0.0,
                hi: 8.0,
                f_lo: -root,
                f_hi: 8.0 - root,
            };
            let mut seen = Vec::new();
            let r = safeguarded_newton(
                |x| {
                    seen.push(x);
                    f(x)
                },
                bracket,
                start,
                1e-12,
                50,
            )
            .unwrap();
            assert_eq!(seen, expected, "root {root}");
            assert_eq!(seen, newton_reference(&f, (0.0, 8.0), start, 1e-12));
            assert_eq!(r.x, root);
        }
    }

    /// A Newton step must be strictly shorter than half the step before it: one of exactly half
    /// (from 2 in `[0, 8]`, the tangent's step of 4 to the root 6, against a first bound of 4)
    /// is replaced by a bisection.
    #[test]
    fn newton_bisects_a_step_of_exactly_half_the_last() {
        let f = |x: f64| (x - 6.0, Some(1.0));
        let bracket = Bracket {
            lo: 0.0,
            hi: 8.0,
            f_lo: -6.0,
            f_hi: 2.0,
        };
        let mut seen = Vec::new();
        safeguarded_newton(
            |x| {
                seen.push(x);
                f(x)
            },
            bracket,
            2.0,
            1e-12,
            50,
        )
        .unwrap();
        assert_eq!(seen, [2.0, 5.0, 6.0]);
        assert_eq!(seen, newton_reference(&f, (0.0, 8.0), 2.0, 1e-12));
    }
}
