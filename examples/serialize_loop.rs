//! Writes the JSON answer of `/solve {}` (201 samples) `N` times, for instruction counts that the
//! machine's load does not move: `valgrind --tool=callgrind` of `N + 1` runs minus one run is
//! `N` writes exactly (`benches/instructions.sh` does the subtraction).
//!
//! `cargo run --release --example serialize_loop -- WRITER N`, WRITER one of `writer` (the
//! service's, `SolveResponse::to_json`), `serde_json` (`serde_json::to_vec`), `zmij` (the
//! trajectory's numbers through the formatter alone), `request` (a distinct body prepared, solved,
//! converted and written: the pipeline's work on a blocking thread) or `none`.

use std::hint::black_box;

use double_support::api::{Endpoint, PreparedSolve};
use double_support_solver::Deadline;

fn main() {
    let mut args = std::env::args().skip(1);
    let writer = args.next().unwrap_or_else(|| "writer".into());
    let n: usize = args.next().map_or(1, |n| n.parse().expect("N is a count"));
    let prepared = PreparedSolve::prepare(b"{}").expect("the paper's case is valid");
    let response = prepared.run(Deadline::default()).expect("a DSP");
    let numbers: Vec<f64> = response
        .trajectory
        .columns()
        .iter()
        .flat_map(|c| c.iter().copied())
        .collect();
    let mut total = 0;
    for _ in 0..n {
        total += match writer.as_str() {
            "writer" => black_box(&response).to_json().len(),
            "serde_json" => serde_json::to_vec(black_box(&response)).unwrap().len(),
            "zmij" => {
                let mut buffer = zmij::Buffer::new();
                black_box(&numbers)
                    .iter()
                    .map(|&x| buffer.format_finite(x).len())
                    .sum()
            }
            "request" => {
                let body = format!(
                    r#"{{"params":{{"foot_separation":{}}}}}"#,
                    0.8 + total as f64 * 1e-12
                );
                let prepared = PreparedSolve::prepare(body.as_bytes()).expect("valid");
                prepared.json(Deadline::default()).expect("a DSP").len()
            }
            "none" => 0,
            other => panic!("unknown writer {other}"),
        };
    }
    println!("{total}");
}
