//! Wrench streams: the paper's teapot trajectory (Section V) and CSV files.

use crate::error::{Error, Result};
use crate::linalg::Vec6;
use std::f64::consts::PI;
use std::path::Path;

/// The external wrench `w_ext` at time `t` (seconds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchSample {
    /// Time in seconds.
    pub t: f64,
    /// `[fx, fy, fz, tx, ty, tz]` acting on the object.
    pub w_ext: Vec6,
}

/// The columns of a wrench CSV, in order.
pub const CSV_HEADER: [&str; 7] = ["t", "fx", "fy", "fz", "tx", "ty", "tz"];

/// The paper's dynamic external wrench (Section V), periodic with period 5 s.
pub fn teapot_wrench(t: f64) -> Vec6 {
    let a = 2.0 + 0.5 * (2.4 * PI * t).sin();
    let s12 = (1.2 * PI * t).sin();
    let c04 = (0.4 * PI * t).cos();
    [
        0.5 * (2.4 * PI * t).cos(),
        a * (0.4 * PI * t).sin(),
        a * c04 - 5.0,
        s12.cos() * c04.sin(),
        s12.sin(),
        s12.cos() * c04.cos(),
    ]
}

/// The teapot trajectory at `t = 0, 0.005, …, 4.995` (1000 instants of 5 ms).
pub fn teapot() -> Vec<WrenchSample> {
    (0..1000)
        .map(|i| {
            let t = i as f64 * 0.005;
            WrenchSample {
                t,
                w_ext: teapot_wrench(t),
            }
        })
        .collect()
}

/// A built-in trajectory by name.
pub fn named(name: &str) -> Result<Vec<WrenchSample>> {
    match name {
        "teapot" => Ok(teapot()),
        other => Err(Error::UnknownTrajectory(other.to_owned())),
    }
}

/// Reads a wrench stream with header `t,fx,fy,fz,tx,ty,tz`.
pub fn read_csv(path: &Path) -> Result<Vec<WrenchSample>> {
    let io = |source| Error::Io {
        path: path.to_owned(),
        action: "cannot read the wrench file",
        source,
    };
    if path.is_dir() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "it is a directory; give a CSV file",
        )));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    parse_csv(file, &path.display().to_string())
}

/// Parses a wrench stream from any reader; `origin` names it in messages.
pub fn parse_csv<R: std::io::Read>(reader: R, origin: &str) -> Result<Vec<WrenchSample>> {
    let bad = |line: usize, problem: String| Error::Wrenches {
        origin: origin.to_owned(),
        line,
        problem,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(reader);
    let mut records = rdr.records();
    let header = match records.next() {
        None => {
            return Err(bad(
                1,
                format!(
                    "the file is empty; expected the header `{}`",
                    CSV_HEADER.join(",")
                ),
            ));
        }
        Some(r) => r.map_err(|e| bad(1, e.to_string()))?,
    };
    let names: Vec<&str> = header.iter().collect();
    if names != CSV_HEADER {
        return Err(bad(
            1,
            format!(
                "the header is `{}`; expected `{}`",
                names.join(","),
                CSV_HEADER.join(",")
            ),
        ));
    }
    let mut out = Vec::new();
    for record in records {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line() as usize);
            bad(line, e.to_string())
        })?;
        let line = record
            .position()
            .map_or(out.len() + 2, |p| p.line() as usize);
        if record.iter().all(|f| f.is_empty()) {
            continue;
        }
        if record.len() != CSV_HEADER.len() {
            return Err(bad(
                line,
                format!(
                    "has {} fields; expected {} ({})",
                    record.len(),
                    CSV_HEADER.len(),
                    CSV_HEADER.join(",")
                ),
            ));
        }
        let mut v = [0.0; 7];
        for (i, (field, x)) in record.iter().zip(v.iter_mut()).enumerate() {
            *x = field.parse::<f64>().map_err(|_| {
                bad(
                    line,
                    format!("column `{}` is `{field}`, not a number", CSV_HEADER[i]),
                )
            })?;
            if !x.is_finite() {
                return Err(bad(
                    line,
                    format!(
                        "column `{}` is `{field}`; every value must be finite",
                        CSV_HEADER[i]
                    ),
                ));
            }
        }
        out.push(WrenchSample {
            t: v[0],
            w_ext: [v[1], v[2], v[3], v[4], v[5], v[6]],
        });
    }
    Ok(out)
}

/// Writes a wrench stream in the same format.
pub fn write_csv<W: std::io::Write>(samples: &[WrenchSample], out: W) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(CSV_HEADER)?;
    for s in samples {
        let mut row = vec![s.t.to_string()];
        row.extend(s.w_ext.iter().map(|x| x.to_string()));
        w.write_record(&row)?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn teapot_starts_as_the_formula_says() {
        let w = teapot_wrench(0.0);
        // t = 0: [0.5, 0, 2 - 5, cos(0) sin(1), sin(0), cos(0) cos(1)].
        let want = [0.5, 0.0, -3.0, 1f64.sin(), 0.0, 1f64.cos()];
        for a in 0..6 {
            assert!((w[a] - want[a]).abs() < 1e-15);
        }
        let traj = teapot();
        assert_eq!(traj.len(), 1000);
        assert!((traj[999].t - 4.995).abs() < 1e-12);
    }

    #[test]
    fn csv_round_trips_and_names_bad_lines() {
        let traj = teapot();
        let mut buf = Vec::new();
        write_csv(&traj[..5], &mut buf).unwrap();
        let back = parse_csv(buf.as_slice(), "x.csv").unwrap();
        assert_eq!(back, traj[..5]);
        let text = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.1,1,2,x,4,5,6\n";
        let e = parse_csv(text.as_bytes(), "x.csv").unwrap_err().to_string();
        assert!(e.contains("x.csv: line 3") && e.contains("`fz`"), "{e}");
        let text = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,NaN\n";
        let e = parse_csv(text.as_bytes(), "x.csv").unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("finite"), "{e}");
        let text = "t,fx,fy,fz,tx,ty\n";
        let e = parse_csv(text.as_bytes(), "x.csv").unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("expected `t,fx"), "{e}");
        let text = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3\n";
        let e = parse_csv(text.as_bytes(), "x.csv").unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("has 4 fields"), "{e}");
    }
}
