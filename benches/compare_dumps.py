#!/usr/bin/env python3
"""Compares two outputs of solver/examples/compare_dump.rs (see benches/compare_solvers.sh).

No case may change between a DSP and none. Where the case's rtol is at most 1e-9 (the sweep's
points, the cases around the paper's at the default 1e-10, and the wide cases that ask for that
much): durations and roots within 1e-9 relative, every work figure within 1e-7 of the case's
largest work figure, the other summary figures reported. Where rtol is looser, the two answers
are judged against the tolerance asked for: durations within 10 rtol.
"""
import sys


def read(path):
    return dict(line.rstrip("\n").split(" ", 1) for line in open(path))


def rtol_of(key):
    return float(key.split("@rtol=")[1]) if "@rtol=" in key else 1e-10


old, new = read(sys.argv[1]), read(sys.argv[2])
assert old.keys() == new.keys()
tight = {"duration": 0.0, "roots": 0.0, "work": 0.0, "figure": 0.0}
loose = {"duration/rtol": 0.0, "work": 0.0}
changed, reasons, dsp, dsp_tight = [], 0, 0, 0
rel = lambda x, y, scale: abs(x - y) / scale if scale > 0 else 0.0
for key in old:
    a, b = old[key], new[key]
    if a.split(" ", 1)[0] != b.split(" ", 1)[0]:
        changed.append((key, a, b))
        continue
    if not a.startswith("dsp "):
        reasons += a != b
        continue
    dsp += 1
    fa, fb = a.split(), b.split()
    da, db = float(fa[1]), float(fb[1])
    ra = [float(v) for v in fa[2][6:].split(",") if v]
    rb = [float(v) for v in fb[2][6:].split(",") if v]
    wa, wb = [float(v) for v in fa[4:12]], [float(v) for v in fb[4:12]]
    scale = max(abs(v) for v in wa + wb)
    ga, gb = [float(v) for v in fa[13:19]], [float(v) for v in fb[13:19]]
    if len(ra) != len(rb) or fa[19] != fb[19]:
        changed.append((key, a, b))
    rtol = rtol_of(key)
    if rtol <= 1e-9:
        dsp_tight += 1
        tight["duration"] = max(tight["duration"], rel(da, db, abs(da)))
        for x, y in zip(ra, rb):
            tight["roots"] = max(tight["roots"], rel(x, y, abs(x)))
        for x, y in zip(wa, wb):
            tight["work"] = max(tight["work"], rel(x, y, scale))
        for x, y in zip(ga, gb):
            tight["figure"] = max(tight["figure"], rel(x, y, max(abs(x), abs(y), 1e-12)))
    else:
        loose["duration/rtol"] = max(loose["duration/rtol"], rel(da, db, abs(da)) / rtol)
        for x, y in zip(wa, wb):
            loose["work"] = max(loose["work"], rel(x, y, scale))
print(f"{len(old)} cases, {dsp} with a DSP in both, {dsp_tight} of them at rtol <= 1e-9")
print("  rtol <= 1e-9, worst relative differences: " +
      ", ".join(f"{k} {v:.2e}" for k, v in tight.items()))
print("  looser rtol, worst: " + ", ".join(f"{k} {v:.2e}" for k, v in loose.items()))
print(f"no-DSP explanations worded differently: {reasons}")
for key, a, b in changed:
    print(f"CHANGED {key}:\n  {a}\n  {b}")
ok = (not changed and tight["duration"] <= 1e-9 and tight["roots"] <= 1e-9
      and tight["work"] <= 1e-7 and loose["duration/rtol"] <= 10)
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
