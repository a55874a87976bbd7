//! A fixed amount of work for instruction counts (`valgrind --tool=callgrind`): the benches'
//! 2000-point L sweep (`sweep`), or `N` solves of the paper's case (`paper`).
//!
//! ```sh
//! cargo build --release -p double-support-solver --example sweep_cost
//! RAYON_NUM_THREADS=1 valgrind --tool=callgrind target/release/examples/sweep_cost sweep 2000 2
//! RAYON_NUM_THREADS=1 valgrind --tool=callgrind target/release/examples/sweep_cost sweep 2000 1
//! valgrind --tool=callgrind target/release/examples/sweep_cost paper 201   # and `paper 1`
//! ```
//!
//! A sweep point costs the difference of the first two counts over 2000 (the sweep again, without
//! the start-up and the axis's values); a solve of the paper's case (2 samples; `paper201`: 201
//! samples) the difference of the last two over 200.

use double_support_solver::params::{Parameter, paper_input};
use double_support_solver::sweep::{Axis, linspace, sweep};
use double_support_solver::{Deadline, Numerics, Params, SolveOptions, solve};

fn main() {
    let mut args = std::env::args().skip(1);
    let what = args.next().unwrap_or_else(|| "sweep".into());
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(2000);
    let numerics = Numerics::default();
    let options = SolveOptions {
        samples: 2,
        epsilon_curve: 0,
    };
    let mut total = 0.0;
    match what.as_str() {
        "sweep" => {
            let axis = [Axis {
                parameter: Parameter::FootSeparation,
                values: linspace(0.7, 1.4, n),
            }];
            let repeats: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
            for _ in 0..repeats {
                let points = sweep(
                    &paper_input(),
                    &axis,
                    &numerics,
                    options,
                    Deadline::default(),
                )
                .expect("no deadline");
                for p in &points {
                    total += p.result.as_ref().map_or(0.0, |s| s.duration);
                }
            }
        }
        "paper" | "paper201" => {
            let options = SolveOptions {
                samples: if what == "paper" { 2 } else { 201 },
                ..options
            };
            let params = Params::parse(&paper_input()).expect("valid");
            for _ in 0..n {
                total += solve(&params, &numerics, options, Deadline::default())
                    .expect("a DSP")
                    .duration;
            }
        }
        "time" => {
            let axis = [Axis {
                parameter: Parameter::FootSeparation,
                values: linspace(0.7, 1.4, 2000),
            }];
            for chunk in std::env::var("CHUNKS")
                .unwrap_or("8,2000".into())
                .split(',')
                .map(|c| c.parse::<usize>().unwrap())
            {
                let mut best = f64::INFINITY;
                for _ in 0..n {
                    let t = std::time::Instant::now();
                    let points: Vec<_> = double_support_solver::sweep::Points::new(
                        &paper_input(),
                        &axis,
                        &numerics,
                        options,
                        Deadline::default(),
                    )
                    .chunked(chunk)
                    .collect();
                    best = best.min(t.elapsed().as_secs_f64());
                    total += points.len() as f64;
                }
                eprintln!("chunk {chunk}: best {:.3} ms", best * 1e3);
            }
        }
        "timesweep" => {
            let axis = [Axis {
                parameter: Parameter::FootSeparation,
                values: linspace(0.7, 1.4, 2000),
            }];
            let mut best = f64::INFINITY;
            for _ in 0..n {
                let t = std::time::Instant::now();
                let points = sweep(
                    &paper_input(),
                    &axis,
                    &numerics,
                    options,
                    Deadline::default(),
                )
                .expect("no deadline");
                best = best.min(t.elapsed().as_secs_f64());
                total += points.len() as f64;
            }
            eprintln!("sweep(): best {:.3} ms", best * 1e3);
        }
        other => panic!("unknown {other}"),
    }
    println!("{total}");
}
