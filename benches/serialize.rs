//! What the answer of `/solve {}` (201 samples, 86 kB, 4,422 numbers) costs to write as JSON:
//! `serialize/solve_json` is the service's writer (`SolveResponse::to_json`),
//! `serialize/serde_json` the same bytes through `serde_json::to_vec` (the reference the writer is
//! tested against), and `serialize/zmij_numbers` only the formatter on the trajectory's numbers
//! (the floor of any writer with these bytes). `serialize_cpu/…` are the same three timed on the
//! thread's CPU clock (`CLOCK_THREAD_CPUTIME_ID`), which other processes on a busy machine do not
//! advance.
//!
//! `cargo bench --bench serialize`; BENCHMARKS.md records the figures.

use std::hint::black_box;

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use double_support::api::solve::SolveResponse;
use double_support::api::{Endpoint, PreparedSolve};
use double_support_solver::Deadline;

fn answer() -> SolveResponse {
    let prepared = PreparedSolve::prepare(b"{}").expect("the paper's case is valid");
    let response = prepared.run(Deadline::default()).expect("a DSP");
    assert_eq!(response.to_json(), serde_json::to_vec(&response).unwrap());
    response
}

fn group<M: Measurement>(mut group: BenchmarkGroup<'_, M>, response: &SolveResponse) {
    group.bench_function("solve_json", |b| b.iter(|| black_box(response).to_json()));
    group.bench_function("serde_json", |b| {
        b.iter(|| serde_json::to_vec(black_box(response)).expect("serializes"))
    });
    let numbers: Vec<f64> = response
        .trajectory
        .columns()
        .iter()
        .flat_map(|c| c.iter().copied())
        .collect();
    group.bench_function("zmij_numbers", |b| {
        b.iter(|| {
            let mut buffer = zmij::Buffer::new();
            black_box(&numbers)
                .iter()
                .map(|&x| buffer.format_finite(x).len())
                .sum::<usize>()
        })
    });
    group.finish();
}

fn wall(c: &mut Criterion) {
    group(c.benchmark_group("serialize"), &answer());
}

fn cpu(c: &mut Criterion<ThreadCpu>) {
    group(c.benchmark_group("serialize_cpu"), &answer());
}

/// The calling thread's CPU time, ns.
struct ThreadCpu(WallTime);

fn thread_cpu_ns() -> f64 {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    unsafe extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut t = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec for the call to fill.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(rc, 0, "clock_gettime");
    t.tv_sec as f64 * 1e9 + t.tv_nsec as f64
}

impl Measurement for ThreadCpu {
    type Intermediate = f64;
    type Value = f64;
    fn start(&self) -> f64 {
        thread_cpu_ns()
    }
    fn end(&self, started: f64) -> f64 {
        thread_cpu_ns() - started
    }
    fn add(&self, a: &f64, b: &f64) -> f64 {
        a + b
    }
    fn zero(&self) -> f64 {
        0.0
    }
    fn to_f64(&self, value: &f64) -> f64 {
        *value
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        self.0.formatter()
    }
}

criterion_group!(serialize, wall);
criterion_group! {
    name = serialize_cpu;
    config = Criterion::default().with_measurement(ThreadCpu(WallTime));
    targets = cpu
}
criterion_main!(serialize, serialize_cpu);
