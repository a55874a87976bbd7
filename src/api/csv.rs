//! CSV renderings (`Accept: text/csv`): a header row naming each column with its unit, then
//! one row per sample. Numbers are written in Rust's shortest round-trip form.

use std::fmt::Write;

use super::types::{TRAJECTORY_COLUMNS, TrajectoryDto};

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
}
