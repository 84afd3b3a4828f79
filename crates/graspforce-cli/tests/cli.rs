//! The real binary: outputs of the interface contract and its exit codes.

mod common;

use common::{PUSHING_UP, SQUARE_PRISM, example, file, run, scratch, text};

#[test]
fn info_json_has_the_contract_keys_and_the_paper_counts() {
    let out = run(&["info", example("teapot_a.toml").to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["contacts"], 4);
    assert_eq!(v["friction_sides"], 10);
    assert_eq!(v["primitive_wrenches"], 40);
    assert_eq!(v["vertices"], 861);
    assert_eq!(v["max_adjacency"], 13);
    assert_eq!(v["adjacency_histogram"]["6"], 751);
    assert_eq!(v["adjacency_histogram"]["13"], 110);
    assert_eq!(v["force_closure"], true);
    assert!(v["offline_ms"].as_f64().unwrap() > 0.0);
}

#[test]
fn info_prints_a_readable_summary() {
    let out = run(&["info", example("teapot_b.toml").to_str().unwrap()]);
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(s.contains("vertices") && s.contains("1626"), "{s}");
    assert!(s.contains("force closure") && s.contains("yes"), "{s}");
}

#[test]
fn solve_writes_the_contract_csv() {
    let path = scratch("a.csv");
    let out = run(&[
        "solve",
        example("teapot_a.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let csv = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1001);
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(
        &header[..9],
        [
            "t", "sigma", "vertex", "f1_n", "f1_o", "f1_t", "f1_x", "f1_y", "f1_z"
        ]
    );
    assert_eq!(header.len(), 3 + 4 * 6);
    assert_eq!(header[26], "f4_z");
    let first: Vec<f64> = lines[1].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(first.len(), header.len());
    assert_eq!(first[0], 0.0);
    assert!(first[1] > 0.0);
    let last_t: f64 = lines[1000].split(',').next().unwrap().parse().unwrap();
    assert!((last_t - 4.995).abs() < 1e-12);
    let summary = text(&out.stderr);
    assert!(summary.contains("1000 instants"), "{summary}");
}

#[test]
fn solve_reads_a_wrench_csv_and_every_method_agrees() {
    let wrenches = scratch("w.csv");
    std::fs::write(
        &wrenches,
        "t,fx,fy,fz,tx,ty,tz\n0,0,0,-3,0,0,0\n0.01,0.5,0.2,-4,1,-2,0.5\n",
    )
    .unwrap();
    let mut sigmas = Vec::new();
    for method in ["paper", "all-vertices", "simplex"] {
        let out = run(&[
            "solve",
            example("teapot_b.toml").to_str().unwrap(),
            "--wrenches",
            wrenches.to_str().unwrap(),
            "--method",
            method,
        ]);
        assert!(out.status.success(), "{method}: {}", text(&out.stderr));
        let s = text(&out.stdout);
        let col: Vec<f64> = s
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
            .collect();
        assert_eq!(col.len(), 2);
        sigmas.push(col);
    }
    for s in &sigmas[1..] {
        for (a, b) in s.iter().zip(&sigmas[0]) {
            assert!((a - b).abs() <= 1e-9 * b.abs());
        }
    }
}

#[test]
fn a_grasp_that_is_not_force_closure_is_refused() {
    // Four contacts pushing up: nothing can pull the object down.
    let path = file("up.toml", PUSHING_UP);
    for args in [
        vec!["info", path.to_str().unwrap()],
        vec!["solve", path.to_str().unwrap(), "--trajectory", "teapot"],
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = text(&out.stderr);
        assert!(err.contains("not force-closure"), "{err}");
        assert!(err.contains("up.toml"), "{err}");
        assert!(out.stdout.is_empty() || args[0] == "info");
    }
    let out = run(&["info", path.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["force_closure"], false);
    // The wrench it cannot resist pulls the object down (or twists it).
    assert!(v["unresisted_wrench"].is_array());
}

#[test]
fn usage_errors_exit_with_2() {
    let out = run(&["solve", example("teapot_a.toml").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn solve_defaults_to_the_exact_walk_and_certifies_it() {
    let out = run(&[
        "solve",
        example("teapot_b.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--certificate",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("by walk"));
    let lines: Vec<serde_json::Value> = text(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 1000);
    for v in &lines {
        let support = v["support"].as_array().unwrap();
        assert_eq!(support.len(), 6);
        let sigma: f64 = support.iter().map(|s| s["lambda"].as_f64().unwrap()).sum();
        assert!((sigma - v["sigma"].as_f64().unwrap()).abs() <= 1e-12);
        for key in ["primal_residual", "dual_residual", "duality_gap"] {
            assert!(v[key].as_f64().unwrap() <= 1e-9, "{key}: {v}");
        }
        assert_eq!(v["dual"].as_array().unwrap().len(), 6);
    }
}

#[test]
fn a_certificate_needs_the_walk() {
    let out = run(&[
        "solve",
        example("teapot_a.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--method",
        "paper",
        "--certificate",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--method walk"));
}

#[test]
fn solve_reports_forces_outside_the_cones_for_the_paper_method() {
    let grasp = file(
        "square.toml",
        SQUARE_PRISM.replace("friction_sides = 6", "friction_sides = 4"),
    );
    let wrenches = scratch("square_w.csv");
    let mut w = String::from("t,fx,fy,fz,tx,ty,tz\n");
    for i in 0..200 {
        let a = i as f64 * 0.37;
        w.push_str(&format!(
            "{i},{},{},{},{},{},{}\n",
            a.sin() * 8.0,
            (1.3 * a).cos() * 8.0,
            (0.7 * a).sin() * 8.0,
            (2.1 * a).cos() * 5.0,
            (0.3 * a).sin() * 5.0,
            (1.7 * a).cos() * 5.0
        ));
    }
    std::fs::write(&wrenches, w).unwrap();
    let count = |method: &str| -> usize {
        let out = run(&[
            "solve",
            grasp.to_str().unwrap(),
            "--wrenches",
            wrenches.to_str().unwrap(),
            "--method",
            method,
            "--out",
            scratch("sq.csv").to_str().unwrap(),
        ]);
        assert!(out.status.success());
        let err = text(&out.stderr);
        let at = err.find(" instants put a force outside").unwrap();
        err[..at]
            .rsplit(|c: char| !c.is_ascii_digit())
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!(count("paper") > 0);
    assert_eq!(count("walk"), 0);
}

#[test]
fn bench_json_has_the_contract_keys() {
    // Structure only: performance is measured by the bench itself, never asserted here.
    let out = run(&[
        "bench",
        example("teapot_a.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--json",
        "--time",
        "1",
        "--cold",
        "10",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for m in ["simplex", "all_vertices", "paper", "walk"] {
        for k in ["median_ns", "p99_ns", "max_ns"] {
            assert!(v["online"][m][k].as_f64().unwrap() > 0.0, "online.{m}.{k}");
        }
    }
    assert!(v["cold_start"]["median_ns"].as_f64().unwrap() > 0.0);
    assert!(
        v["cold_start"]["max_ns"].as_f64().unwrap()
            >= v["cold_start"]["median_ns"].as_f64().unwrap()
    );
    assert!(v["offline"]["median_ms"].as_f64().unwrap() > 0.0);
    assert!(v["offline"].get("qhull_median_ms").is_some());
    assert_eq!(v["vertices"], 861);
}

#[test]
fn bench_sides_gives_one_row_per_size() {
    let out = run(&[
        "bench",
        example("teapot_b.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--sides",
        "4,6",
        "--json",
        "--time",
        "1",
        "--cold",
        "10",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let sizes = v["sizes"].as_array().unwrap();
    assert_eq!(sizes.len(), 2);
    assert_eq!(sizes[0]["friction_sides"], 4);
    assert_eq!(sizes[1]["friction_sides"], 6);
    assert!(sizes[1]["vertices"].as_u64().unwrap() > sizes[0]["vertices"].as_u64().unwrap());
    let table = run(&[
        "bench",
        example("teapot_b.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--sides",
        "4",
        "--time",
        "1",
        "--cold",
        "5",
    ]);
    assert!(table.status.success());
    assert!(text(&table.stdout).contains("sides"));
}

/// A grasp of `m` contacts spread over a sphere of radius 40, pushing inward.
fn sphere_grasp(m: usize, sides: usize) -> String {
    let mut s = format!("friction_sides = {sides}\n");
    for i in 0..m {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / m as f64;
        let r = (1.0 - z * z).sqrt();
        let phi = i as f64 * std::f64::consts::PI * (3.0 - 5f64.sqrt());
        let p = [40.0 * r * phi.cos(), 40.0 * r * phi.sin(), 40.0 * z];
        s.push_str(&format!(
            "[[contacts]]\nposition = [{}, {}, {}]\nnormal = [{}, {}, {}]\nfriction = 0.5\nmax_force = 10.0\n",
            p[0], p[1], p[2], -p[0], -p[1], -p[2]
        ));
    }
    s
}

#[test]
fn a_build_too_large_for_the_budget_is_refused_before_it_starts() {
    let path = scratch("big.toml");
    std::fs::write(&path, sphere_grasp(10, 64)).unwrap();
    let out = run(&["info", path.to_str().unwrap(), "--max-memory", "64M"]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("nothing was built"), "{err}");
    assert!(err.contains("vertices") && err.contains("GiB"), "{err}");
    assert!(
        err.contains("friction cone sides") && err.contains("--max-memory"),
        "{err}"
    );
}

#[test]
fn a_build_that_outgrows_the_budget_stops() {
    // Too small a budget for even a modest table: the vertex limit stops the build.
    let path = scratch("mid.toml");
    std::fs::write(&path, sphere_grasp(6, 6)).unwrap();
    let out = run(&["info", path.to_str().unwrap(), "--max-memory", "1M"]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("stopped at") && err.contains("memory budget"),
        "{err}"
    );
}

#[test]
fn info_reports_the_table_size() {
    let out = run(&["info", example("teapot_a.toml").to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let bytes = v["table_bytes"].as_u64().unwrap();
    // 1631 bases of 384 bytes are part of it.
    assert!(bytes > 1631 * 384, "{bytes}");
    assert_eq!(v["bases"], 1631);
}

#[cfg(feature = "qhull-compare")]
#[test]
fn bench_times_qhull_on_the_same_wrenches() {
    let out = run(&[
        "bench",
        example("teapot_a.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--sides",
        "4",
        "--json",
        "--time",
        "1",
        "--cold",
        "5",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let offline = &v["sizes"][0]["offline"];
    assert!(offline["qhull_median_ms"].as_f64().unwrap() > 0.0);
    assert!(offline["qhull_over_ours"].as_f64().unwrap() > 0.0);
}

#[test]
fn plot_writes_svg_and_png_figures() {
    let a = example("teapot_a.toml");
    let svg = scratch("forces.svg");
    let png = scratch("forces.png");
    let view = scratch("view.png");
    let view_svg = scratch("view.svg");
    for (args, path) in [
        (
            vec!["plot", a.to_str().unwrap(), "--trajectory", "teapot", "-o"],
            &svg,
        ),
        (
            vec!["plot", a.to_str().unwrap(), "--trajectory", "teapot", "-o"],
            &png,
        ),
        (
            vec![
                "plot",
                a.to_str().unwrap(),
                "--view",
                "--trajectory",
                "teapot",
                "--at",
                "2.0",
                "-o",
            ],
            &view,
        ),
        (vec!["plot", a.to_str().unwrap(), "--view", "-o"], &view_svg),
    ] {
        let mut args = args.clone();
        args.push(path.to_str().unwrap());
        let out = run(&args);
        assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    }
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
    for words in [
        "normal force",
        "friction limit",
        "sigma",
        "contact 1",
        "time [s]",
        "f_n [N]",
    ] {
        assert!(s.contains(words), "{words} missing from the SVG");
    }
    assert!(
        s.contains("vertex changes (34 times)"),
        "the walk changes vertex 34 times on (a)"
    );
    let v = std::fs::read_to_string(&view_svg).unwrap();
    for words in ["front view", "top view", "side view", "x [mm]"] {
        assert!(v.contains(words), "{words} missing from the view");
    }
    for p in [&png, &view] {
        let bytes = std::fs::read(p).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", p.display());
        assert!(bytes.len() > 20_000, "{} looks empty", p.display());
    }
}

#[test]
fn plot_usage_errors_exit_with_2() {
    let a = example("teapot_a.toml");
    let a = a.to_str().unwrap();
    let out = run(&["plot", a, "--trajectory", "teapot", "-o", "forces.jpg"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains(".svg or .png"));
    let out = run(&["plot", a, "-o", "forces.svg"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--trajectory"));
    let out = run(&["plot", a, "--at", "1.0", "-o", "v.svg"]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&[
        "plot",
        a,
        "--trajectory",
        "teapot",
        "-o",
        "/no/such/folder/f.svg",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("does not exist"));
}

#[test]
fn info_reports_grasp_quality() {
    let out = run(&["info", example("teapot_a.toml").to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let eps = v["epsilon"].as_f64().unwrap();
    assert!(eps > 0.0 && eps.is_finite());
    assert!(v["epsilon_torque_scale"].as_f64().unwrap() > 60.0);
    assert_eq!(v["hardest_external_wrench"].as_array().unwrap().len(), 6);
    let out = run(&["info", example("teapot_a.toml").to_str().unwrap()]);
    assert!(text(&out.stdout).contains("Ferrari-Canny"));
}
