#!/usr/bin/env python3
"""Reference iteration counts for the solver's root finders, from SciPy, on the
Alefeld-Potra-Shi test set (Alefeld, Potra & Shi, "Algorithm 748", ACM TOMS 21,
1995, table I): the data that `dsp::roots`'s unit tests read.

    python3 -m venv target/mutants-venv && target/mutants-venv/bin/pip install scipy
    target/mutants-venv/bin/python solver/tests/data/aps_reference.py \
        > solver/tests/data/aps_reference.tsv

The problems are written as the Rust test writes them (`alefeld_potra_shi()` in
solver/src/dsp/roots.rs), expression for expression, so that both evaluate the
same doubles: glibc's `sin`, `cos`, `exp` and `pow` behind both, and `powi`
(Rust's integer power: square and multiply, low bit first) written out below.

Two kinds of rows, tab-separated:

- `brentq  NAME  XTOL  EVALUATIONS  ROOT`: `scipy.optimize.brentq(f, a, b,
  xtol=XTOL, rtol=4 eps, maxiter=200, full_output=True)`. SciPy stops when half
  the bracket is below `(xtol + rtol |x|) / 2`; with `rtol = 4 eps` (SciPy's
  smallest, and its default) that is the solver's `2 eps |b| + xtol / 2` bit for
  bit. EVALUATIONS is SciPy's `function_calls` less the two at the ends (the
  solver's `Root::iterations`); ROOT is the root returned. Numbers are
  written as Python's `repr`, the shortest decimal that reads back to the same double.
- `newton  NAME  START  XTOL  EVALUATIONS  ROOT`: `scipy.optimize.newton(f, START,
  fprime, tol=XTOL, rtol=0, maxiter=100, full_output=True)`, the plain Newton
  iteration, which stops when a step is at most XTOL and returns the point it
  steps to. Written only for starts from which that iteration never meets the
  bisection safeguard of the solver's `safeguarded_newton` (every step strictly
  inside the bracket that the signs seen so far leave, and strictly shorter than
  half the step before, the first one than half the bracket): there the two
  iterations are the same, and the solver evaluates the same points (SciPy
  returns the point one step, below XTOL, past the last it evaluated; the solver
  returns that last one). EVALUATIONS is SciPy's `iterations`; ROOT is the last
  point SciPy evaluated.
"""

import math
import sys

import scipy
from scipy.optimize import brentq, newton

EPS = sys.float_info.epsilon


def powi(x, n):
    """Rust's `f64::powi` (compiler-builtins `__powidf2`): bit for bit."""
    recip = n < 0
    n = abs(n)
    r = 1.0
    while True:
        if n & 1:
            r *= x
        n >>= 1
        if n == 0:
            break
        x *= x
    return 1.0 / r if recip else r


def fmt(v):
    """A number as Rust's `{}` writes an f64 (enough for the parameters here)."""
    v = float(v)
    return str(int(v)) if v.is_integer() else repr(v)


def problems():
    """(name, f, f', (a, b)) as the Rust test lists them (f' None where it has none)."""
    out = []
    out.append(("1", lambda x: math.sin(x) - x / 2.0, lambda x: math.cos(x) - 0.5,
                (math.pi / 2.0, math.pi)))
    for n in range(1, 11):
        def f2(x):
            s = -0.0
            for i in range(1, 21):
                i = float(i)
                s += powi(2.0 * i - 5.0, 2) / powi(x - i * i, 3)
            return -2.0 * s

        def df2(x):
            s = -0.0
            for i in range(1, 21):
                i = float(i)
                s += powi(2.0 * i - 5.0, 2) / powi(x - i * i, 4)
            return 6.0 * s

        n = float(n)
        out.append((f"2, n = {fmt(n)}", f2, df2, (n * n + 1e-9, (n + 1.0) * (n + 1.0) - 1e-9)))
    for a, b in [(-40.0, -1.0), (-100.0, -2.0), (-200.0, -3.0)]:
        out.append((f"3, a = {fmt(a)}, b = {fmt(b)}",
                    lambda x, a=a, b=b: a * x * math.exp(b * x),
                    lambda x, a=a, b=b: a * (1.0 + b * x) * math.exp(b * x),
                    (-9.0, 31.0)))
    for n in [4, 6, 8, 10, 12]:
        for a, bracket in [(0.2, (0.0, 5.0)), (1.0, (0.95, 4.05))]:
            out.append((f"4, a = {fmt(a)}, n = {n}",
                        lambda x, n=n, a=a: powi(x, n) - a,
                        lambda x, n=n: float(n) * powi(x, n - 1),
                        bracket))
    out.append(("5", lambda x: math.sin(x) - 0.5, math.cos, (0.0, 1.5)))
    for n in [1, 2, 3, 4, 5, 20, 40, 60, 80, 100]:
        n = float(n)
        out.append((f"6, n = {fmt(n)}",
                    lambda x, n=n: 2.0 * x * math.exp(-n) - 2.0 * math.exp(-n * x) + 1.0,
                    lambda x, n=n: 2.0 * math.exp(-n) + 2.0 * n * math.exp(-n * x),
                    (0.0, 1.0)))
    for n in [5.0, 10.0, 20.0]:
        out.append((f"7, n = {fmt(n)}",
                    lambda x, n=n: (1.0 + powi(1.0 - n, 2)) * x - powi(1.0 - n * x, 2),
                    lambda x, n=n: 1.0 + powi(1.0 - n, 2) + 2.0 * n * (1.0 - n * x),
                    (0.0, 1.0)))
    for n in [2, 5, 10, 15, 20]:
        out.append((f"8, n = {n}",
                    lambda x, n=n: x * x - powi(1.0 - x, n),
                    lambda x, n=n: 2.0 * x + float(n) * powi(1.0 - x, n - 1),
                    (0.0, 1.0)))
    for n in [1.0, 2.0, 4.0, 5.0, 8.0, 15.0, 20.0]:
        out.append((f"9, n = {fmt(n)}",
                    lambda x, n=n: (1.0 + powi(1.0 - n, 4)) * x - powi(1.0 - n * x, 4),
                    lambda x, n=n: 1.0 + powi(1.0 - n, 4) + 4.0 * n * powi(1.0 - n * x, 3),
                    (0.0, 1.0)))
    for n in [1, 5, 10, 15, 20]:
        m = float(n)
        out.append((f"10, n = {n}",
                    lambda x, n=n, m=m: math.exp(-m * x) * (x - 1.0) + powi(x, n),
                    lambda x, n=n, m=m: math.exp(-m * x) * (1.0 - m * (x - 1.0))
                    + m * powi(x, n - 1),
                    (0.0, 1.0)))
    for n in [2.0, 5.0, 15.0, 20.0]:
        out.append((f"11, n = {fmt(n)}",
                    lambda x, n=n: (n * x - 1.0) / ((n - 1.0) * x),
                    lambda x, n=n: 1.0 / ((n - 1.0) * x * x),
                    (0.01, 1.0)))
    for n in [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 13.0, 21.0, 33.0]:
        out.append((f"12, n = {fmt(n)}",
                    lambda x, n=n: math.pow(x, 1.0 / n) - math.pow(n, 1.0 / n),
                    lambda x, n=n: math.pow(x, 1.0 / n - 1.0) / n,
                    (1.0, 100.0)))
    out.append(("13", lambda x: 0.0 if x == 0.0 else x * math.exp(-1.0 / (x * x)), None,
                (-1.0, 4.0)))
    for n in [1.0, 5.0, 20.0, 40.0]:
        out.append((f"14, n = {fmt(n)}",
                    lambda x, n=n: n / 20.0 * (x / 1.5 + math.sin(x) - 1.0) if x >= 0.0
                    else -n / 20.0,
                    None,
                    (-1e4, math.pi / 2.0)))
    for n in list(range(20, 41)) + list(range(100, 1001, 100)):
        n = float(n)

        def f15(x, n=n):
            if x < 0.0:
                return -0.859
            if x > 2e-3 / (1.0 + n):
                return math.e - 1.859
            return math.exp((n + 1.0) * x / 2.0 * 1000.0) - 1.859

        out.append((f"15, n = {fmt(n)}", f15, None, (-1e4, 1e-4)))
    return out


def pure_newton_path(f, df, bracket, start, xtol):
    """The points the plain Newton iteration evaluates from `start`, or None if the solver's
    safeguard would replace one of its steps by a bisection (then the two differ)."""
    lo, hi = bracket
    neg, pos = (lo, hi) if f(lo) < 0.0 else (hi, lo)
    x, last = start, abs(hi - lo)
    path = []
    for _ in range(100):
        path.append(x)
        fx, d = f(x), df(x)
        if fx == 0.0 or not math.isfinite(d) or d == 0.0:
            return None
        if fx < 0.0:
            neg = x
        else:
            pos = x
        nxt = x - fx / d
        if abs(nxt - x) <= xtol:
            return path
        low, high = min(neg, pos), max(neg, pos)
        if not (low < nxt < high and abs(nxt - x) < 0.5 * last) or high - low <= xtol:
            return None
        last = abs(nxt - x)
        x = nxt
    return None


def main():
    out = sys.stdout
    out.write(f"# scipy {scipy.__version__}; regenerate with solver/tests/data/aps_reference.py\n")
    for xtol in [1e-7, 1e-15]:
        for name, f, _, (a, b) in problems():
            root, r = brentq(f, a, b, xtol=xtol, rtol=4 * EPS, maxiter=200, full_output=True)
            assert r.converged, name
            out.write(f"brentq\t{name}\t{xtol!r}\t{r.function_calls - 2}\t{float(root)!r}\n")
    for name, f, df, (a, b) in problems():
        if df is None:
            continue
        xtol = 1e-12 * abs(b - a)
        for k in range(1, 10):
            start = a + k / 10.0 * (b - a)
            path = pure_newton_path(f, df, (a, b), start, xtol)
            if path is None:
                continue
            seen = []

            def logged(x, f=f):
                seen.append(x)
                return f(x)

            root, r = newton(logged, start, df, tol=xtol, rtol=0.0, maxiter=100,
                             full_output=True)
            assert r.converged, name
            # SciPy's root is the point it stepped to from the last one it evaluated.
            assert r.iterations == len(seen) and seen == path, (name, start, seen, path)
            out.write(f"newton\t{name}\t{start!r}\t{xtol!r}\t{r.iterations}\t{float(seen[-1])!r}\n")


if __name__ == "__main__":
    main()
