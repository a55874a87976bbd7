#!/usr/bin/env python3
"""An hour of two feet at 1 kHz through `POST /fit` (BENCHMARKS.md, "/fit"): the largest trace
the endpoint is made for (3.6 million samples of each foot, ~90 MB of CSV), against the release
binary on a fresh port with the defaults (the 10 s deadline included).

The trace is made from the real one (tests/data/example_vertical_grf.csv, one foot at 100 Hz):
one of its strides, heel strike to heel strike at the 50 N threshold, resampled to 1 kHz by
linear interpolation and repeated for an hour; the other foot is the same half a stride later.
It is posted as `text/csv` (`t,vertical_left,vertical_right`) with `hip_height=0.92` and
`foot_separation=0.6`, and the answer's status, wall clock, the service's CPU (user + system,
/proc/PID/stat) and the number of DSPs fitted are printed as one JSON line.

    cargo build --release --bin double-support
    python3 benches/http/fit_hour.py [--seconds 3600] [--rate 1000] [--bin PATH] [--port 8098]

Standard-library Python only.
"""

import argparse
import bisect
import http.client
import json
import os
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RELEASE = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release")


def one_stride():
    t, f = [], []
    with open(os.path.join(ROOT, "tests", "data", "example_vertical_grf.csv")) as lines:
        for line in lines:
            a, b = line.split(",")
            t.append(float(a))
            f.append(float(b))
    strikes = [i for i in range(1, len(f)) if f[i - 1] < 50.0 <= f[i]]
    # The third and fourth heel strikes: a whole stride away from the recording's start.
    i, j = strikes[2], strikes[3]
    return t[i:j + 1], f[i:j + 1]


def resample(t, f, period, rate):
    n = int(round(period * rate))
    out = []
    for k in range(n):
        x = t[0] + k / rate
        m = min(max(bisect.bisect_right(t, x), 1), len(t) - 1)
        w = (x - t[m - 1]) / (t[m] - t[m - 1])
        out.append(f[m - 1] + w * (f[m] - f[m - 1]))
    return out


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as stat:
        rest = stat.read().rsplit(")", 1)[1].split()
    return (int(rest[11]) + int(rest[12])) / os.sysconf("SC_CLK_TCK")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=3600.0)
    parser.add_argument("--rate", type=float, default=1000.0)
    parser.add_argument("--bin", default=os.path.join(RELEASE, "double-support"))
    parser.add_argument("--port", type=int, default=8098)
    args = parser.parse_args()

    t, f = one_stride()
    period = t[-1] - t[0]
    template = resample(t, f, period, args.rate)
    n_stride = len(template)
    half = n_stride // 2
    samples = int(args.seconds * args.rate)
    rows = ["t,vertical_left,vertical_right"]
    for k in range(samples):
        rows.append(f"{k / args.rate:.3f},{template[k % n_stride]:.2f},"
                    f"{template[(k + half) % n_stride]:.2f}")
    body = ("\n".join(rows) + "\n").encode()

    server = subprocess.Popen([args.bin, "serve", "--bind", f"127.0.0.1:{args.port}"],
                              env={**os.environ, "RUST_LOG": "warn"},
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    try:
        server.stdout.readline()  # listening on …
        conn = http.client.HTTPConnection("127.0.0.1", args.port, timeout=600)
        before = cpu_seconds(server.pid)
        started = time.monotonic()
        conn.request("POST", "/fit?hip_height=0.92&foot_separation=0.6", body=body,
                     headers={"Content-Type": "text/csv"})
        response = conn.getresponse()
        answer = response.read()
        wall = time.monotonic() - started
        time.sleep(0.2)
        cpu = cpu_seconds(server.pid) - before
        result = {"status": response.status, "samples_per_foot": samples,
                  "body_bytes": len(body), "stride_s": round(period, 3),
                  "wall_s": round(wall, 2), "service_cpu_s": round(cpu, 2),
                  "load_average": open("/proc/loadavg").read().split()[:3]}
        if response.status == 200:
            fit = json.loads(answer)
            result["dsps"] = len(fit["dsps"])
            result["stances"] = fit["stances"]
            result["dsp_mean_s"] = fit["dsp"]["mean"]
        else:
            result["problem"] = answer[:300].decode(errors="replace")
        print(json.dumps(result))
    finally:
        server.terminate()
        server.wait()


if __name__ == "__main__":
    main()
