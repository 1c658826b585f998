//! `steerfeel train` and `steerfeel recognize` end to end on a small simulated population, the
//! real comma2k19 log through its column map, and bad input.

mod common;

use common::{path_str as s, stderr, stdout, steerfeel, tmp_dir, train, workspace};
use std::path::Path;
use std::process::Output;

/// Runs `steerfeel recognize --model <model>` followed by `args`.
fn recognize(model: &Path, args: &[&str]) -> Output {
    let mut all = vec!["recognize", "--model", s(model)];
    all.extend_from_slice(args);
    steerfeel(&all)
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("one JSON object")
}

/// Fails with a message containing every `needle`, and leaves `out` unwritten.
fn fails_with(o: &Output, needles: &[&str]) {
    assert!(!o.status.success(), "should fail: {}", stdout(o));
    let e = stderr(o);
    for n in needles {
        assert!(e.contains(n), "`{n}` not in: {e}");
    }
    assert_eq!(e.trim().lines().count(), 1, "one line: {e}");
}

fn sum_probabilities(v: &serde_json::Value) -> f64 {
    ["aggressive", "normal", "conservative"]
        .iter()
        .map(|k| v[k].as_f64().unwrap())
        .sum()
}

#[test]
fn train_and_recognize_a_simulated_population() {
    let d = tmp_dir("pop");
    let pop = d.join("pop");
    // 16 drivers (4 / 8 / 4): about 180 events, enough for the CLI's plumbing; the acceptance
    // figures on ~300 events are in crates/style/tests/e2e_sim.rs.
    let o = steerfeel(&[
        "population",
        "--drivers",
        "16",
        "--seed",
        "4",
        "--out",
        s(&pop),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let model = d.join("model.json");
    let report = d.join("report.json");
    let o = train(&pop, &model, Some(&report));
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    println!("{text}");
    for needle in [
        "retained variance",
        "FCM clusters",
        "FCM labels vs latent truth",
        "held-out accuracy vs FCM labels",
        "held-out confusion",
        "a=2:",
        "a=10:",
    ] {
        assert!(text.contains(needle), "`{needle}` missing");
    }
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(r["drivers"], 16);
    let sizes: u64 = ["aggressive", "normal", "conservative"]
        .iter()
        .map(|k| r["cluster_sizes"][k].as_u64().unwrap())
        .sum();
    assert_eq!(sizes, r["events_kept"].as_u64().unwrap());
    assert_eq!(r["hidden_size_formula"].as_array().unwrap().len(), 9);
    // regression guard: bar is the paper's 100 % held-out accuracy (Fig. 2), on about 300 events
    // in crates/style/tests/e2e_sim.rs; these 16 drivers measured 96.5 %.
    assert!(r["held_out_accuracy"].as_f64().unwrap() >= 0.9);
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    assert_eq!(m["format_version"], 2);
    // Same logs and seed: same model bytes.
    let model2 = d.join("model2.json");
    assert!(train(&pop, &model2, None).status.success());
    assert_eq!(
        std::fs::read(&model).unwrap(),
        std::fs::read(&model2).unwrap()
    );

    // What FCM clusters: the drivers by default, the events with `--features paper` (the
    // paper's pipeline), and what `--cluster` says when given.
    assert_eq!(r["options"]["cluster"], "drivers");
    assert!(
        r["driver_cluster_sizes"].is_object(),
        "{}",
        r["driver_cluster_sizes"]
    );
    for (extra, want) in [
        (&["--features", "paper"][..], "events"),
        (
            &["--features", "paper", "--cluster", "drivers"][..],
            "drivers",
        ),
        (&["--cluster", "events"][..], "events"),
    ] {
        let out = d.join("cluster.json");
        let rep = d.join("cluster-report.json");
        let mut args = vec![
            "train",
            "--logs",
            s(&pop),
            "--out",
            s(&out),
            "--report",
            s(&rep),
        ];
        args.extend_from_slice(extra);
        let o = steerfeel(&args);
        assert!(o.status.success(), "{extra:?}: {}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&rep).unwrap()).unwrap();
        assert_eq!(v["options"]["cluster"], want, "{extra:?}");
        assert_eq!(
            v["driver_cluster_sizes"].is_null(),
            want == "events",
            "{extra:?}"
        );
    }

    // A directory of logs without truth.csv trains too, without agreement figures.
    let bare = d.join("bare");
    std::fs::create_dir_all(&bare).unwrap();
    for k in 0..4 {
        let name = format!("driver_{k:03}.csv");
        std::fs::copy(pop.join(&name), bare.join(&name)).unwrap();
    }
    // Four drivers are too few to cluster drivers (the default): refused, the option named, no
    // model written; clustering the events, they train.
    let o = train(&bare, &d.join("bare.json"), None);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("clustering drivers"), "{}", stderr(&o));
    assert!(!d.join("bare.json").exists());
    let o = steerfeel(&[
        "train",
        "--logs",
        s(&bare),
        "--out",
        s(&d.join("bare.json")),
        "--cluster",
        "events",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("from 4 drivers"), "{}", stdout(&o));
    assert!(!stdout(&o).contains("latent truth"), "{}", stdout(&o));

    // One log, once and continuous, text and JSON.
    let log = pop.join("driver_000.csv");
    let v = json(&recognize(&model, &["--log", s(&log), "--json"]));
    assert!(["aggressive", "normal", "conservative"].contains(&v["style"].as_str().unwrap()));
    assert_eq!(v["events_used"], 1);
    assert!((sum_probabilities(&v["probabilities"]) - 1.0).abs() < 1e-9);
    let p = &v["probabilities"];
    let top = ["aggressive", "normal", "conservative"]
        .into_iter()
        .max_by(|a, b| p[a].as_f64().unwrap().total_cmp(&p[b].as_f64().unwrap()))
        .unwrap();
    assert_eq!(v["style"], top);
    let v = json(&recognize(
        &model,
        &["--log", s(&log), "--mode", "continuous", "--json"],
    ));
    // regression guard: continuous mode uses every event of the drive, not just the first;
    // measured 11 events on this log.
    assert!(v["events_used"].as_u64().unwrap() >= 9);
    let o = recognize(&model, &["--log", s(&log)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("style: "), "{}", stdout(&o));

    // The population scored against truth.csv (here the training drivers themselves).
    let v = json(&recognize(&model, &["--population", s(&pop), "--json"]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 16);
    let truth = std::fs::read_to_string(pop.join("truth.csv")).unwrap();
    let agree = rows
        .iter()
        .filter(|row| row["recognized_style"] == row["truth_style"])
        .count();
    assert!((v["accuracy_vs_truth"].as_f64().unwrap() - agree as f64 / 16.0).abs() < 1e-12);
    for (row, line) in rows.iter().zip(truth.lines().skip(1)) {
        let mut cells = line.split(',');
        assert_eq!(row["driver"], cells.next().unwrap());
        assert_eq!(row["truth_style"], cells.next().unwrap());
        assert_eq!(row["log"], cells.next().unwrap());
    }
    // regression guard: bar is the paper's 95 % online accuracy against FCM labels (Fig. 3);
    // measured 87.5 % on these 16 training drivers.
    assert!(v["accuracy_vs_fcm"].as_f64().unwrap() >= 0.85, "{v}");

    // The real log through its column map: |angle| stays below the threshold, so the plain
    // no-event answer, never a made-up style.
    let real = workspace().join("data/real/comma2k19-rav4-60s.csv");
    let map = workspace().join("crates/style/maps/comma2k19-rav4.toml");
    assert!(
        real.exists(),
        "{} is part of the repository",
        real.display()
    );
    {
        let args = ["--log", s(&real), "--columns", s(&map)];
        let o = recognize(&model, &args);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stdout(&o).contains("no steering event"), "{}", stdout(&o));
        let mut with_json = args.to_vec();
        with_json.push("--json");
        let v = json(&recognize(&model, &with_json));
        assert!(v["style"].is_null());
        assert_eq!(v["events_used"], 0);
        assert!(v["message"].as_str().unwrap().contains("4.6 deg"));
    }

    bad_logs_and_models(&d, &model, &log);
    let _ = std::fs::remove_dir_all(&d);
}

/// Every bad input: one clear line naming the problem, non-zero exit, no output file.
fn bad_logs_and_models(d: &Path, model: &Path, good_log: &Path) {
    let text = std::fs::read_to_string(good_log).unwrap();
    let full: Vec<String> = text.lines().take(400).map(String::from).collect();
    let write = |name: &str, lines: &[String]| {
        let p = d.join(name);
        std::fs::write(&p, lines.join("\n") + "\n").unwrap();
        p
    };
    let rec = |log: &Path| recognize(model, &["--log", s(log), "--json"]);

    // A steerfeel log is read through its measured `ecu_` columns: a bad cell there is named.
    let full_cols: Vec<&str> = full[0].split(',').collect();
    let ecu_speed = full_cols
        .iter()
        .position(|c| *c == "ecu_speed_mps")
        .unwrap();
    let mut bad = full.clone();
    let mut cells: Vec<&str> = bad[20].split(',').collect();
    cells[ecu_speed] = "NaN";
    bad[20] = cells.join(",");
    let p = write("ecu-nan.csv", &bad);
    fails_with(&rec(&p), &["ecu-nan.csv:21", "ecu_speed_mps", "not finite"]);

    // The rest on a log in our own names without the measured columns (any other log source).
    let keep: Vec<usize> = (0..full_cols.len())
        .filter(|&i| !full_cols[i].starts_with("ecu_"))
        .collect();
    let mut lines: Vec<String> = full
        .iter()
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            keep.iter().map(|&i| cells[i]).collect::<Vec<_>>().join(",")
        })
        .collect();
    let header = lines[0].clone();

    // Missing column.
    let cols: Vec<&str> = header.split(',').collect();
    let yaw = cols.iter().position(|c| *c == "yaw_rate_radps").unwrap();
    let drop_col = |l: &String| {
        l.split(',')
            .enumerate()
            .filter(|(i, _)| *i != yaw)
            .map(|(_, c)| c)
            .collect::<Vec<_>>()
            .join(",")
    };
    let p = write(
        "missing.csv",
        &lines.iter().map(drop_col).collect::<Vec<_>>(),
    );
    fails_with(
        &rec(&p),
        &["missing.csv", "missing column `yaw_rate_radps`"],
    );

    // The log with the cell at 0-based `row` and `col` replaced by `value`.
    let with_cell = |row: usize, col: usize, value: &str| {
        let mut bad = lines.clone();
        let mut cells: Vec<&str> = bad[row].split(',').collect();
        cells[col] = value;
        bad[row] = cells.join(",");
        bad
    };

    // Non-numeric cell at line 11, column 3.
    let p = write("text.csv", &with_cell(10, 2, "abc"));
    fails_with(
        &rec(&p),
        &[
            "text.csv:11",
            "steering_wheel_angle_rad",
            "column 3",
            "`abc`",
        ],
    );

    // NaN.
    let p = write("nan.csv", &with_cell(20, 1, "NaN"));
    fails_with(&rec(&p), &["nan.csv:21", "speed_mps", "not finite"]);

    // Time going backwards at line 31.
    let p = write("back.csv", &with_cell(30, 0, "0.1"));
    fails_with(&rec(&p), &["back.csv:31", "time_s", "does not increase"]);

    // Models of the wrong version or shape.
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(model).unwrap()).unwrap();
    // A format-1 model, from before the speed-choice features: refused by version, not by shape.
    let mut v1 = m.clone();
    v1["format_version"] = 1.into();
    let p = d.join("v1.json");
    std::fs::write(&p, v1.to_string()).unwrap();
    let o = recognize(&p, &["--log", s(good_log)]);
    fails_with(&o, &["v1.json", "format version 1", "version 2"]);
    let mut shape = m.clone();
    shape["network"]["hidden_bias"] = serde_json::json!([0.0, 1.0]);
    let p = d.join("shape.json");
    std::fs::write(&p, shape.to_string()).unwrap();
    let o = recognize(&p, &["--log", s(good_log)]);
    fails_with(&o, &["shape.json", "network.hidden_bias", "10"]);
    // A driver-feature model (the default) without its normalization, or with a row of the
    // wrong length in it.
    assert_eq!(m["features"], "driver");
    let mut bare = m.clone();
    bare.as_object_mut().unwrap().remove("normalization");
    let p = d.join("bare.json");
    std::fs::write(&p, bare.to_string()).unwrap();
    let o = recognize(&p, &["--log", s(good_log)]);
    fails_with(&o, &["bare.json", "normalization", "missing"]);
    let mut short = m.clone();
    short["normalization"]["mean"][3] = serde_json::json!([0.0, 1.0]);
    let p = d.join("short-norm.json");
    std::fs::write(&p, short.to_string()).unwrap();
    let o = recognize(&p, &["--log", s(good_log)]);
    fails_with(&o, &["short-norm.json", "normalization.mean"]);

    // Training from a population with a broken log writes nothing.
    let pop = d.join("badpop");
    std::fs::create_dir_all(&pop).unwrap();
    lines.truncate(50);
    std::fs::write(pop.join("a.csv"), lines.join("\n") + "\n").unwrap();
    std::fs::copy(d.join("text.csv"), pop.join("b.csv")).unwrap();
    std::fs::write(
        pop.join("truth.csv"),
        "driver,style,log\n0,normal,a.csv\n1,aggressive,b.csv\n",
    )
    .unwrap();
    let out = d.join("never.json");
    let rep = d.join("never-report.json");
    let o = train(&pop, &out, Some(&rep));
    fails_with(&o, &["b.csv:11", "`abc`"]);
    assert!(!out.exists() && !rep.exists());

    // A truth.csv that lists a driver twice, or a driver without an id: refused, line named.
    for (truth, needle) in [
        (
            "driver,style,log\n0,normal,a.csv\n0,aggressive,b.csv\n",
            "truth.csv:3",
        ),
        ("driver,style,log\n,normal,a.csv\n", "truth.csv:2"),
    ] {
        std::fs::write(pop.join("truth.csv"), truth).unwrap();
        let o = train(&pop, &out, Some(&rep));
        fails_with(&o, &[needle, "`driver`"]);
        assert!(!out.exists() && !rep.exists());
    }

    // A population directory that does not exist: the path and the OS reason, each once.
    let missing = d.join("no-such-population");
    let o = train(&missing, &out, None);
    fails_with(&o, &["no-such-population"]);
    let e = stderr(&o);
    assert_eq!(e.matches("os error").count(), 1, "{e}");
    let leftovers: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("never"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn help_has_examples() {
    for cmd in ["train", "recognize"] {
        let o = steerfeel(&[cmd, "--help"]);
        assert!(o.status.success());
        let h = stdout(&o);
        assert!(h.contains("Examples:"), "{h}");
        assert!(h.contains(&format!("steerfeel {cmd} --")), "{h}");
    }
    // --log and --population are exclusive, one is required.
    let o = steerfeel(&["recognize", "--model", "m.json"]);
    assert!(!o.status.success());
    let o = steerfeel(&[
        "recognize",
        "--model",
        "m.json",
        "--log",
        "a.csv",
        "--population",
        "p",
    ]);
    assert!(!o.status.success());
}
