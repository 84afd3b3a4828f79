//! What `solve` writes for one instant: the CSV header and rows, and the certificate's JSON
//! line.

use crate::contact::is_soft;
use crate::num::Num;
use graspforce::{Certificate, ForceTable, Grasp, Solution, WrenchSample};
use serde_json::json;
use std::fmt::Write as _;

/// A row is written only when every number of it is finite.
pub(super) fn finite(sol: &Solution, sigma_exact: Option<f64>) -> Result<(), String> {
    let forces = || sol.forces.iter().flat_map(|f| f.numbers());
    let sigmas = [sol.sigma, sigma_exact.unwrap_or(0.0)];
    if sigmas.iter().all(|x| x.is_finite()) && forces().all(|x| x.is_finite()) {
        return Ok(());
    }
    let worst = forces().fold(0.0f64, |m, x| if x.is_finite() { m } else { *x });
    let exact = match sigma_exact {
        Some(s) => format!(", sigma_exact = {}", Num(s)),
        None => String::new(),
    };
    Err(format!(
        "the answer is not finite (sigma = {}{exact}, a force component {}): the wrench is \
         too large for double precision; give it in larger units",
        Num(sol.sigma),
        Num(worst)
    ))
}

/// The columns of the CSV: `t,sigma`, then `sigma_exact` with `--exact`, `vertex`, and per
/// contact `i` its local force `fi_n,fi_o,fi_t` (eq. 1), its object-frame force
/// `fi_x,fi_y,fi_z` and, for a soft contact alone, its torsion `fi_tau` about the normal.
pub(super) struct Columns {
    /// Per contact: whether it has a `fi_tau` column.
    torsion: Vec<bool>,
    /// Whether there is a `sigma_exact` column.
    exact: bool,
}

impl Columns {
    pub(super) fn of(grasp: &Grasp, exact: bool) -> Columns {
        Columns {
            torsion: grasp.contacts().iter().map(is_soft).collect(),
            exact,
        }
    }

    /// The header line, without its line end.
    pub(super) fn header(&self) -> String {
        let mut h = String::from("t,sigma");
        if self.exact {
            h.push_str(",sigma_exact");
        }
        h.push_str(",vertex");
        for (i, &torsion) in self.torsion.iter().enumerate() {
            let i = i + 1;
            for c in ["n", "o", "t", "x", "y", "z"] {
                let _ = write!(h, ",f{i}_{c}");
            }
            if torsion {
                let _ = write!(h, ",f{i}_tau");
            }
        }
        h
    }

    /// One CSV row, with its line end, every number in its shortest exact form;
    /// `sigma_exact` is written when the columns have it.
    pub(super) fn row(&self, r: &mut String, t: f64, sol: &Solution, sigma_exact: Option<f64>) {
        Num(t).push_to(r);
        field(r, sol.sigma);
        if self.exact {
            field(r, sigma_exact.unwrap_or(f64::NAN));
        }
        r.push(',');
        push_integer(r, sol.vertex);
        for (f, &torsion) in sol.forces.iter().zip(&self.torsion) {
            for &x in f.local.iter().chain(&f.object) {
                field(r, x);
            }
            if torsion {
                field(r, f.torsion);
            }
        }
        r.push('\n');
    }
}

/// `,x`, the number in its shortest exact form.
fn field(r: &mut String, x: f64) {
    r.push(',');
    Num(x).push_to(r);
}

/// `n` in decimal, without the formatting machinery.
fn push_integer(r: &mut String, n: u32) {
    let mut digits = [0u8; 10];
    let mut start = digits.len();
    let mut n = n;
    loop {
        start -= 1;
        digits[start] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    for &d in &digits[start..] {
        r.push(char::from(d));
    }
}

/// One JSON line: the instant, its answer, and the evidence that it is optimal. Each
/// support member names its contact and its generator's place among that contact's
/// (`edge`, from 1: the cone edge `j` of eq. 5 for a point contact).
pub(super) fn certificate_line(
    table: &ForceTable,
    s: &WrenchSample,
    sol: &Solution,
) -> Result<String, String> {
    let c = Certificate::of(table, &s.w_ext, sol).ok_or_else(|| {
        format!(
            "the walk's answer has no basis to certify (status {:?})",
            sol.status
        )
    })?;
    let wrenches = table.wrenches();
    let support: Vec<_> = c
        .support
        .iter()
        .zip(&c.lambda)
        .map(|(&k, &l)| {
            let i = wrenches.contact[k as usize] as usize;
            json!({
                "wrench": k,
                "contact": i + 1,
                "edge": k as usize - wrenches.of_contact(i).start + 1,
                "lambda": l,
            })
        })
        .collect();
    let mut line = json!({
        "t": s.t,
        "sigma": sol.sigma,
        "vertex": sol.vertex,
        "basis": sol.basis,
        "steps": sol.steps,
        "support": support,
        "dual": c.dual,
        "primal_residual": c.primal_residual,
        "dual_residual": c.dual_residual,
        "duality_gap": c.duality_gap,
        "over_bound": sol.sigma > 1.0,
    })
    .to_string();
    line.push('\n');
    Ok(line)
}

#[cfg(test)]
mod tests {
    use super::push_integer;

    #[test]
    fn integers_are_written_as_display_writes_them() {
        for n in [0, 1, 9, 10, 99, 100, 4_294_967_295, 1_000_000_007, 12_345] {
            let mut s = String::from("x");
            push_integer(&mut s, n);
            assert_eq!(s, format!("x{n}"));
        }
    }
}
