//! `mcint merge` trusts nothing in a state file: one test per state the hostile review found
//! merged although no run could write it, each made by editing one field of a state that
//! `mcint integrate --state-out` wrote, and each seen to merge (or to merge into NaN) before
//! the checks were added. Every refusal is exit status 2, nothing on standard output, and one
//! `error:` line naming the part and what was wrong.

#![cfg(feature = "cli")]

mod common;

use common::{mcint, one_line_error, stdout, temp_dir};
use mcint::estimate::{Integral, MeanVar, Unit};
use mcint::experiment::state::{IntegralProblem, IntegralState, merge};
use mcint::sampler::{SamplerKind, Scramble};
use serde_json::{Value, json};
use std::path::PathBuf;
use std::process::Command;

/// A scratch folder under the system's temporary folder, removed when the test ends.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        Scratch(temp_dir(&format!("merge-states-{name}")))
    }

    /// Runs `mcint integrate` with 256 samples and `extra` options (the 2-D gaussian unless
    /// they name a function), writing its state to `name` here, and returns the state.
    fn integrate(&self, name: &str, extra: &[&str]) -> Value {
        let path = self.0.join(name);
        let p = path.to_str().unwrap();
        let function: &[&str] = if extra.contains(&"--function") {
            &[]
        } else {
            &["--function", "gaussian", "--dim", "2"]
        };
        let args = [
            &["integrate", "--samples", "256", "--state-out", p][..],
            function,
            extra,
        ]
        .concat();
        let o = mcint(&args, None);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
    }

    /// Two states of one problem, seeds 1 and 2.
    fn pair(&self, extra: &[&str]) -> (Value, Value) {
        (
            self.integrate("seed1.json", &[extra, &["--seed", "1"]].concat()),
            self.integrate("seed2.json", &[extra, &["--seed", "2"]].concat()),
        )
    }

    /// Writes `state` to `name` here; its path.
    fn put(&self, name: &str, state: &Value) -> String {
        let path = self.0.join(name);
        std::fs::write(&path, state.to_string()).unwrap();
        path.to_str().unwrap().to_owned()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `mcint merge parts…` must fail with one error line holding every needle.
fn refused(parts: &[&str], needles: &[&str]) -> String {
    let args = [&["merge"][..], parts].concat();
    let err = one_line_error(&args);
    for n in needles {
        assert!(err.contains(n), "{parts:?}: {err}");
    }
    err
}

/// Every value in `v`, recursively, is neither null nor a non-finite number.
fn all_finite(v: &Value) -> bool {
    match v {
        Value::Null => false,
        Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        Value::Array(a) => a.iter().all(all_finite),
        Value::Object(o) => o.values().all(all_finite),
        _ => true,
    }
}

/// Merges `parts` as JSON and returns the merged object, which must be finite throughout.
fn merged(parts: &[&str]) -> Value {
    let args = [&["merge"][..], parts, &["--json"]].concat();
    let o = mcint(&args, None);
    assert!(
        o.status.success(),
        "{parts:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(all_finite(&v), "{v}");
    v
}

/// Replicate counts are added with a check: 16 and 2^32 − 1 replicates no longer merge to 15,
/// and a single part holds at most the 2^20 replicates a run allows.
#[test]
fn replicate_counts_do_not_wrap_at_2_32() {
    let s = Scratch::new("replicates");
    let (a, mut b) = s.pair(&[]);
    b["integral"]["replicates"] = json!(u32::MAX);
    b["integral"]["units"]["count"] = json!(u32::MAX);
    let (a, b) = (s.put("a.json", &a), s.put("b.json", &b));
    refused(
        &[&a, &b],
        &["b.json", "4294967295 replicates", "at most 2^20"],
    );
}

/// Sample counts are added with a check: 256 and 2^64 − 1 samples no longer merge to 255.
#[test]
fn sample_counts_do_not_wrap_at_2_64() {
    let s = Scratch::new("samples");
    let (a, mut b) = s.pair(&["--sampler", "uniform"]);
    b["integral"]["samples"] = json!(u64::MAX);
    b["integral"]["units"]["count"] = json!(u64::MAX);
    let (a, b) = (s.put("a.json", &a), s.put("b.json", &b));
    refused(
        &[&a, &b],
        &["b.json", "sample count", "18446744073709551615"],
    );
}

/// A mean outside the function's range is refused; where the range is unbounded, sums that
/// overflow are refused rather than printed as null.
#[test]
fn overflowing_means_are_refused() {
    let s = Scratch::new("means");
    let (a, mut b) = s.pair(&[]);
    b["integral"]["units"]["mean"] = json!(1e308);
    let (a, b) = (s.put("a.json", &a), s.put("b.json", &b));
    refused(&[&a, &b], &["b.json", "mean 1e308", "outside [0.0, 1.0]"]);

    // The product peak's bound Π a² overflows at a = 1e155: the merged sums are checked.
    let peak = ["--function", "product-peak", "--dim", "1", "--a", "1e155"];
    let extra = [&peak[..], &["--sampler", "uniform"]].concat();
    let (mut c, mut d) = s.pair(&extra);
    for (v, m2) in [(&mut c, 1e308), (&mut d, 1.5e308)] {
        v["integral"]["units"]["mean"] = json!(1e308);
        v["integral"]["units"]["m2"] = json!(m2);
    }
    let (c, d) = (s.put("c.json", &c), s.put("d.json", &d));
    refused(&[&c, &d], &["not finite", "overflow"]);
}

/// A function name no run uses is refused, even when every part agrees on it.
#[test]
fn unknown_functions_are_refused() {
    let s = Scratch::new("function");
    let (mut a, mut b) = s.pair(&[]);
    for v in [&mut a, &mut b] {
        v["problem"]["function"] = json!("nope");
    }
    let (a, b) = (s.put("a.json", &a), s.put("b.json", &b));
    refused(
        &[&a, &b],
        &["a.json", "unknown function 'nope'", "expected one of"],
    );
}

/// `a = −1` is refused for a family that needs `a > 0`, as `integrate --a -1` is.
#[test]
fn negative_a_is_refused() {
    let s = Scratch::new("a");
    let (mut a, mut b) = s.pair(&[]);
    for v in [&mut a, &mut b] {
        v["problem"]["a"] = json!([-1.0, -1.0]);
    }
    let (a, b) = (s.put("a.json", &a), s.put("b.json", &b));
    refused(&[&a, &b], &["a.json", "gaussian family needs a > 0"]);
}

/// `u = 7` is refused, as `integrate --u 7` is.
#[test]
fn u_outside_the_unit_interval_is_refused() {
    let s = Scratch::new("u");
    let (mut a, mut b) = s.pair(&[]);
    for v in [&mut a, &mut b] {
        v["problem"]["u"] = json!([7.0, 7.0]);
    }
    let (a, b) = (s.put("a.json", &a), s.put("b.json", &b));
    refused(&[&a, &b], &["a.json", "parameter u", "[0, 1]"]);
}

/// An edited dimension is refused: one that disagrees with the lengths of `a` and `u`, with the
/// stored exact value, with the test functions' limit or with the sampler's.
#[test]
fn edited_dimensions_are_refused() {
    let s = Scratch::new("dim");
    let (a, b) = s.pair(&[]);
    let both = |name: &str, dim: usize, params: usize| {
        let mut paths = Vec::new();
        for (k, v) in [&a, &b].into_iter().enumerate() {
            let mut v = v.clone();
            v["problem"]["dim"] = json!(dim);
            v["problem"]["a"] = json!(vec![3.0; params]);
            v["problem"]["u"] = json!(vec![0.5; params]);
            paths.push(s.put(&format!("{name}{k}.json"), &v));
        }
        paths
    };
    let p = both("lengths", 3, 2);
    refused(&[&p[0], &p[1]], &["2 values of a for dimension 3"]);
    let p = both("three", 3, 3);
    refused(&[&p[0], &p[1]], &["exact value", "disagrees"]);
    let p = both("huge", 70000, 70000);
    refused(&[&p[0], &p[1]], &["dimension 70000", "maximum of 65536"]);
    let p = both("sobol", 30000, 30000);
    refused(
        &[&p[0], &p[1]],
        &["dimension 30000", "sobol design's maximum of 21201"],
    );
}

/// A design `integrate` refuses is refused: Sobol with digit permutations, Halton with Owen
/// scrambling, a scramble for a sampler that takes none, an unscrambled Keister run.
#[test]
fn designs_integrate_refuses_are_refused() {
    let s = Scratch::new("design");
    let (a, b) = s.pair(&[]);
    let both = |name: &str, sampler: &str, scramble: Value| {
        let mut paths = Vec::new();
        for (k, v) in [&a, &b].into_iter().enumerate() {
            let mut v = v.clone();
            v["problem"]["sampler"] = json!(sampler);
            v["problem"]["scramble"] = scramble.clone();
            paths.push(s.put(&format!("{name}{k}.json"), &v));
        }
        paths
    };
    let p = both("sobol", "sobol", json!("permute"));
    refused(
        &[&p[0], &p[1]],
        &["sobol sampler does not support scramble 'permute'"],
    );
    let p = both("halton", "halton", json!("owen"));
    refused(
        &[&p[0], &p[1]],
        &["halton sampler does not support scramble 'owen'"],
    );
    let p = both("lhs", "lhs", json!("owen"));
    refused(&[&p[0], &p[1]], &["lhs sampler is random by construction"]);

    let keister = ["--function", "keister", "--sampler", "halton"];
    let (mut c, mut d) = s.pair(&keister);
    for v in [&mut c, &mut d] {
        v["problem"]["scramble"] = json!("none");
    }
    let (c, d) = (s.put("c.json", &c), s.put("d.json", &d));
    refused(&[&c, &d], &["keister", "infinite at the origin"]);
}

/// `exact` is recomputed from the problem: a stored value that disagrees is refused, and the
/// merged report gives the recomputed one.
#[test]
fn forged_exact_values_are_refused() {
    let s = Scratch::new("exact");
    let (a, b) = s.pair(&[]);
    let exact = a["exact"].as_f64().unwrap();
    let (pa, pb) = (s.put("a.json", &a), s.put("b.json", &b));
    assert_eq!(merged(&[&pa, &pb])["exact"].as_f64(), Some(exact));
    let cases = [
        ("half", json!(0.5), "exact value 0.5 disagrees with 0.3258"),
        (
            "null",
            Value::Null,
            "no exact value, but its problem's exact integral is 0.3258",
        ),
    ];
    for (name, forged, needle) in cases {
        let mut paths = Vec::new();
        for (k, v) in [&a, &b].into_iter().enumerate() {
            let mut v = v.clone();
            v["exact"] = forged.clone();
            paths.push(s.put(&format!("{name}{k}.json"), &v));
        }
        refused(&[&paths[0], &paths[1]], &[&format!("{name}0.json"), needle]);
    }
}

/// An edit of a state.
type Edit = dyn Fn(&mut Value);

/// Counts that disagree with each other or with the design are refused.
#[test]
fn inconsistent_counts_are_refused() {
    let s = Scratch::new("counts");
    let (a, b) = s.pair(&[]);
    let pa = s.put("a.json", &a);
    let edited = |name: &str, edit: &dyn Fn(&mut Value)| {
        let mut v = b.clone();
        edit(&mut v);
        s.put(name, &v)
    };
    let cases: Vec<(&str, &Edit, &[&str])> = vec![
        (
            "nonfinite.json",
            &|v| v["integral"]["nonfinite"] = json!(5000),
            &["5000 non-finite samples", "at most 4080"],
        ),
        (
            "m2.json",
            &|v| v["integral"]["units"]["m2"] = json!(1e300),
            &["m2 = 1e300", "above"],
        ),
        (
            "replicates.json",
            &|v| {
                v["integral"]["replicates"] = json!(2_000_000);
                v["integral"]["units"]["count"] = json!(2_000_000);
            },
            &["2000000 replicates", "at most 2^20"],
        ),
        (
            "sobol-samples.json",
            &|v| v["integral"]["samples"] = json!((1u64 << 32) + 1),
            &["4294967297 samples", "limit of 4294967296"],
        ),
        (
            "unit.json",
            &|v| v["integral"]["unit"] = json!("samples"),
            &["units are samples", "replicates"],
        ),
        (
            "units.json",
            &|v| v["integral"]["units"]["count"] = json!(17),
            &["unit count 17 does not match the 16"],
        ),
        (
            "extra.json",
            &|v| v["integral"]["degeneracy"] = json!("collapsed"),
            &["unknown field `degeneracy`"],
        ),
    ];
    for (name, edit, needles) in cases {
        let p = edited(name, edit);
        refused(&[&pa, &p], &[&[name][..], needles].concat());
    }

    // A jittered grid of 1000 points in 2-D does not exist.
    let (c, mut d) = s.pair(&["--sampler", "stratified"]);
    d["integral"]["samples"] = json!(1000);
    let (c, d) = (s.put("c.json", &c), s.put("d.json", &d));
    refused(&[&c, &d], &["d.json", "m^2 samples", "961 and 1024"]);

    // Samples left out as non-finite are not units: 255 of 256 leave one.
    let (e, mut f) = s.pair(&["--sampler", "uniform"]);
    f["integral"]["nonfinite"] = json!(255);
    let (e, f) = (s.put("e.json", &e), s.put("f.json", &f));
    refused(
        &[&e, &f],
        &["f.json", "unit count 256 does not match the 1"],
    );
}

/// A part is read with a size cap: a state padded past 8 MiB is refused before it is parsed.
#[test]
fn oversized_parts_are_refused() {
    let s = Scratch::new("size");
    let (a, b) = s.pair(&[]);
    let pa = s.put("a.json", &a);
    let path = s.0.join("big.json");
    let mut text = b.to_string();
    text.push_str(&" ".repeat(8 << 20));
    std::fs::write(&path, text).unwrap();
    refused(
        &[&pa, path.to_str().unwrap()],
        &["big.json", "holds more than 8.0 MiB"],
    );
}

/// The numeric leaves of `v`, as JSON pointers.
fn numeric_fields(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Number(_) => out.push(at),
        Value::Array(a) => {
            for (k, x) in a.iter().enumerate() {
                numeric_fields(x, format!("{at}/{k}"), out);
            }
        }
        Value::Object(o) => {
            for (k, x) in o {
                numeric_fields(x, format!("{at}/{k}"), out);
            }
        }
        _ => {}
    }
}

/// Every numeric field of a valid state, set to each of 0, −1, null, "NaN", 1e300, 2^32 + 1 and
/// 2^64 − 1, in one part or in both: the merge either succeeds with finite output or fails with
/// one error line, never a panic and never a null in its output.
#[test]
fn every_numeric_field_edit_merges_finitely_or_is_refused() {
    let s = Scratch::new("fields");
    let values = [
        json!(0),
        json!(-1),
        Value::Null,
        json!("NaN"),
        json!(1e300),
        json!((1u64 << 32) + 1),
        json!(u64::MAX),
    ];
    let (mut succeeded, mut failed) = (0, 0);
    for extra in [&[][..], &["--sampler", "uniform"]] {
        let (a, b) = s.pair(extra);
        let mut fields = Vec::new();
        numeric_fields(&b, String::new(), &mut fields);
        assert_eq!(fields.len(), 13, "{fields:?}");
        for field in &fields {
            for value in &values {
                let edit = |v: &Value| {
                    let mut v = v.clone();
                    *v.pointer_mut(field).unwrap() = value.clone();
                    v
                };
                for both in [false, true] {
                    let first = if both { edit(&a) } else { a.clone() };
                    let (pa, pb) = (s.put("a.json", &first), s.put("b.json", &edit(&b)));
                    let o = mcint(&["merge", &pa, &pb, "--json"], None);
                    let err = String::from_utf8_lossy(&o.stderr);
                    let what = format!("{field} = {value} (both: {both}): {err}");
                    match o.status.code() {
                        Some(0) => {
                            let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
                            assert!(all_finite(&v), "{what}: {v}");
                            succeeded += 1;
                        }
                        Some(2) => {
                            assert!(o.stdout.is_empty(), "{what}");
                            assert_eq!(err.trim_end().lines().count(), 1, "{what}");
                            assert!(err.starts_with("error: "), "{what}");
                            failed += 1;
                        }
                        c => panic!("exit {c:?}: {what}"),
                    }
                }
            }
        }
    }
    // Both outcomes occur: a seed of 0 is as good as any, an m2 of 1e300 is not.
    assert!(
        succeeded > 0 && failed > 0,
        "{succeeded} merged, {failed} refused"
    );
}

/// 20,000 parts merge, each checked against the first, with hashed seed and duplicate checks.
#[test]
fn twenty_thousand_parts_merge() {
    const PARTS: u64 = 20_000;
    let s = Scratch::new("many");
    let base = s.integrate("base.json", &[]);
    let mean = base["integral"]["units"]["mean"].as_f64().unwrap();
    let mut names = Vec::new();
    for k in 0..PARTS {
        let mut v = base.clone();
        v["seed"] = json!(k);
        // Distinct data, within the function's range: no part is a relabelled copy.
        v["integral"]["units"]["mean"] = json!(mean + k as f64 * 1e-12);
        let name = format!("{k}.json");
        std::fs::write(s.0.join(&name), v.to_string()).unwrap();
        names.push(name);
    }
    let o = Command::new(env!("CARGO_BIN_EXE_mcint"))
        .current_dir(&s.0)
        .arg("merge")
        .args(&names)
        .arg("--json")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(all_finite(&v), "{v}");
    assert_eq!(v["parts"], PARTS);
    assert_eq!(v["replicates"], 16 * PARTS);
    let expected = mean + (PARTS - 1) as f64 / 2.0 * 1e-12;
    assert!(
        (v["estimate"].as_f64().unwrap() - expected).abs() < 1e-12,
        "{v}"
    );

    // One relabelled copy among them is found, however far apart the two are.
    let mut copy = base.clone();
    copy["seed"] = json!(PARTS);
    std::fs::write(s.0.join("copy.json"), copy.to_string()).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_mcint"))
        .current_dir(&s.0)
        .arg("merge")
        .args(&names)
        .arg("copy.json")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("copy.json holds exactly the data of 0.json"),
        "{err}"
    );
}

/// The library's `merge` on 100,000 in-memory parts.
#[test]
fn a_hundred_thousand_parts_merge_in_memory() {
    const PARTS: u64 = 100_000;
    let problem = IntegralProblem {
        function: "gaussian".into(),
        dim: 2,
        a: vec![3.0; 2],
        u: vec![0.5; 2],
        sampler: SamplerKind::Sobol,
        scramble: Some(Scramble::Owen),
    };
    let exact = mcint::experiment::functions::TestFunction::new(
        mcint::experiment::functions::Family::Gaussian,
        2,
        &[3.0],
        &[0.5],
    )
    .unwrap()
    .exact();
    let parts: Vec<(PathBuf, IntegralState)> = (0..PARTS)
        .map(|k| {
            let units = MeanVar::from_moments(16, 0.3 + k as f64 * 1e-12, 1e-6);
            let integral = Integral::from_units(units, Unit::Replicates, 256, 16, 0);
            let state = IntegralState::new(problem.clone(), k, exact, &integral);
            (PathBuf::from(format!("part{k}")), state)
        })
        .collect();
    let m = merge(&parts).unwrap();
    assert_eq!(m.integral.replicates, 16 * PARTS as u32);
    assert_eq!(m.integral.units.count(), 16 * PARTS);
    assert_eq!(m.seeds.len(), PARTS as usize);
    let expected = 0.3 + (PARTS - 1) as f64 / 2.0 * 1e-12;
    assert!((m.integral.estimate.mean - expected).abs() < 1e-12);
    assert!(m.integral.estimate.std_error.is_finite());
}
