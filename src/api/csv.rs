//! CSV renderings (`Accept: text/csv`): a header row naming each column with its unit, then
//! one row per sample. Numbers are written in Rust's shortest round-trip form.

use std::fmt::Write;

use super::types::{PointStatus, SweepPointDto, SweepResponse, TRAJECTORY_COLUMNS, TrajectoryDto};

/// The header cell of a column: `name [unit]`.
fn header(name: &str, unit: &str) -> String {
    format!("{name} [{unit}]")
}

/// A trajectory as CSV: the columns of [`TRAJECTORY_COLUMNS`], one row per sample.
pub fn trajectory(trajectory: &TrajectoryDto) -> String {
    let columns = trajectory.columns();
    let rows = columns.iter().map(|c| c.len()).min().unwrap_or(0);
    let mut out = String::with_capacity((rows + 1) * columns.len() * 20);
    let headers: Vec<String> = TRAJECTORY_COLUMNS
        .iter()
        .map(|(name, unit)| header(name, unit))
        .collect();
    out.push_str(&headers.join(","));
    out.push('\n');
    for row in 0..rows {
        for (i, column) in columns.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "{:?}", column[row]);
        }
        out.push('\n');
    }
    out
}

/// The unit of a numeric field of `params` (API.md), for sweep axis headers.
pub fn parameter_unit(name: &str) -> &'static str {
    match name {
        "gravity" => "m/s^2",
        "hip_height" | "foot_separation" => "m",
        "mass" => "kg",
        "theta_rear_start" | "theta_front_end" => "rad",
        "theta_dot_rear_start" => "rad/s",
        "speed_start" => "m/s",
        "front_force_end" | "min_normal_force" => "N",
        _ => "1",
    }
}

/// A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
fn text_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The summary columns of a sweep point after its axis values: name, unit, value.
type PointColumn = (
    &'static str,
    &'static str,
    fn(&SweepPointDto) -> Option<f64>,
);

const POINT_COLUMNS: [PointColumn; 13] = [
    ("duration", "s", |p| p.duration),
    ("force_rear_start", "N", |p| {
        p.summary.map(|s| s.force_rear_start)
    }),
    ("force_rear_end", "N", |p| {
        p.summary.map(|s| s.force_rear_end)
    }),
    ("force_rear_min", "N", |p| {
        p.summary.map(|s| s.force_rear_min)
    }),
    ("force_rear_max", "N", |p| {
        p.summary.map(|s| s.force_rear_max)
    }),
    ("displacement", "m", |p| p.summary.map(|s| s.displacement)),
    ("speed_end", "m/s", |p| p.summary.map(|s| s.speed_end)),
    ("speed_mean", "m/s", |p| p.summary.map(|s| s.speed_mean)),
    ("work_total_positive", "J", |p| {
        p.summary.map(|s| s.work.total.positive)
    }),
    ("work_total_negative", "J", |p| {
        p.summary.map(|s| s.work.total.negative)
    }),
    ("work_total_net", "J", |p| {
        p.summary.map(|s| s.work.total.net)
    }),
    ("kinetic_energy_change", "J", |p| {
        p.summary.map(|s| s.kinetic_energy_change)
    }),
    ("speed_mismatch", "m/s", |p| {
        p.periodicity.map(|s| s.speed_mismatch)
    }),
];

/// A sweep's points as CSV, one row per grid point in order: the axis values, `status`, the
/// summary figures (empty where the point has no DSP), `feasible` and `error`.
pub fn sweep_points(sweep: &SweepResponse) -> String {
    let mut headers: Vec<String> = sweep
        .axes
        .iter()
        .map(|a| header(&a.parameter, parameter_unit(&a.parameter)))
        .collect();
    headers.push("status".into());
    headers.extend(
        POINT_COLUMNS
            .iter()
            .map(|(name, unit, _)| header(name, unit)),
    );
    headers.push("feasible".into());
    headers.push("error".into());
    let mut out = headers.join(",");
    out.push('\n');
    for point in &sweep.points {
        let mut cells: Vec<String> = sweep
            .axes
            .iter()
            .map(|a| {
                point
                    .values
                    .get(&a.parameter)
                    .map(|v| format!("{v:?}"))
                    .unwrap_or_default()
            })
            .collect();
        cells.push(
            match point.status {
                PointStatus::Ok => "ok",
                PointStatus::NoSolution => "no_solution",
            }
            .into(),
        );
        cells.extend(
            POINT_COLUMNS
                .iter()
                .map(|(_, _, get)| get(point).map(|v| format!("{v:?}")).unwrap_or_default()),
        );
        cells.push(
            point
                .constraints
                .as_ref()
                .map(|c| c.feasible.to_string())
                .unwrap_or_default(),
        );
        cells.push(point.error.as_deref().map(text_field).unwrap_or_default());
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-sample trajectory whose every column is `[first, 2.0]`.
    fn two_samples(first: f64) -> TrajectoryDto {
        let column = vec![first, 2.0];
        TrajectoryDto {
            t: vec![0.0, 0.5],
            theta_rear: column.clone(),
            theta_dot_rear: column.clone(),
            theta_ddot_rear: column.clone(),
            theta_front: column.clone(),
            theta_dot_front: column.clone(),
            theta_ddot_front: column.clone(),
            length_rear: column.clone(),
            length_front: column.clone(),
            length_rate_rear: column.clone(),
            length_rate_front: column.clone(),
            force_rear: column.clone(),
            force_front: column.clone(),
            hip_x: column.clone(),
            hip_velocity: column.clone(),
            speed: column.clone(),
            power_rear: column.clone(),
            power_front: column.clone(),
            normal_rear: column.clone(),
            tangential_rear: column.clone(),
            normal_front: column.clone(),
            tangential_front: column,
        }
    }

    #[test]
    fn trajectory_csv_has_a_header_with_units_and_one_row_per_sample() {
        let text = trajectory(&two_samples(1e-15));
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert!(lines[0].starts_with("t [s],theta_rear [rad],theta_dot_rear [rad/s],"));
        assert!(lines[0].ends_with(",tangential_front [N]"));
        assert!(lines[1].starts_with("0.0,1e-15,1e-15,"));
        assert_eq!(lines[2].split(',').count(), TRAJECTORY_COLUMNS.len());
        assert!(lines[2].starts_with("0.5,2.0,"));
    }

    #[test]
    fn text_fields_with_commas_or_quotes_are_quoted() {
        assert_eq!(text_field("plain"), "plain");
        assert_eq!(text_field("a, b"), "\"a, b\"");
        assert_eq!(text_field("say \"x\""), "\"say \"\"x\"\"\"");
    }
}
