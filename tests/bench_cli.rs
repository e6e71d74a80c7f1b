//! `vdyn bench --json`: the fields of the line are there and are finite and positive (no
//! timing assertions: machines are noisy).

use std::process::Command;

fn bench_json(model: &str, steps: usize) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(["bench", model, "--steps", &steps.to_string(), "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("vdyn runs");
    assert!(
        out.status.success(),
        "vdyn bench failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("utf-8");
    assert_eq!(text.lines().count(), 1, "one line of JSON: {text}");
    serde_json::from_str(&text).expect("valid JSON")
}

fn positive(v: &serde_json::Value, field: &str) -> f64 {
    let x = v[field]
        .as_f64()
        .unwrap_or_else(|| panic!("{field} is not a number: {v}"));
    assert!(x.is_finite() && x > 0.0, "{field} = {x}");
    x
}

#[test]
fn floating_tree_generic_and_generated() {
    let v = bench_json("models/floating_tree.yaml", 200);
    assert_eq!(v["model"], "floating_tree");
    assert_eq!(v["steps"], 200);
    let generic = positive(&v, "generic_us");
    let generated = positive(&v, "generated_us");
    let ratio = positive(&v, "ratio");
    assert!((ratio - generic / generated).abs() <= 1e-12 * ratio);
    let realtime = positive(&v, "realtime_factor");
    assert!((realtime - 1e3 / generated).abs() <= 1e-9 * realtime);
    let worst = positive(&v, "worst_us");
    assert!(worst >= generated);
    // Both solvers run the same algorithm from the same state: same Newton iterations.
    assert_eq!(
        v["generic_iterations_mean"], v["generated_iterations_mean"],
        "{v}"
    );
    assert!(v["generic_iterations_max"].as_u64().is_some_and(|n| n >= 1));
    // The generated C step, timed in the same run from the same state: same iterations.
    let c = positive(&v, "c_us");
    let c_ratio = positive(&v, "c_ratio");
    assert!((c_ratio - generated / c).abs() <= 1e-12 * c_ratio);
    positive(&v, "c_mean_us");
    assert!(positive(&v, "c_worst_us") >= c);
    assert!(positive(&v, "c_p999_us") >= c);
    assert_eq!(
        v["c_iterations_mean"], v["generated_iterations_mean"],
        "{v}"
    );
}

#[test]
fn truck_three_solvers_with_tail_statistics() {
    let v = bench_json("models/truck.yaml", 20);
    assert_eq!(v["model"], "truck");
    positive(&v, "generic_us");
    let generated = positive(&v, "generated_us");
    positive(&v, "ratio");
    positive(&v, "realtime_factor");
    let worst = positive(&v, "worst_us");
    positive(&v, "c_us");
    assert_eq!(
        v["c_iterations_mean"], v["generated_iterations_mean"],
        "{v}"
    );
    // 20 steps in the default 5 rounds; the tail statistics are order statistics of the
    // same samples: median <= p99.9 <= worst.
    assert_eq!(v["rounds"], 5, "{v}");
    let p999 = positive(&v, "generated_p999_us");
    assert!(generated <= p999 && p999 <= worst, "{v}");
    for field in ["generic_p999_us", "c_p999_us"] {
        positive(&v, field);
    }
    let over = v["over_3x_median"].as_u64().expect("a count");
    assert!(over <= 20, "{v}");
}
