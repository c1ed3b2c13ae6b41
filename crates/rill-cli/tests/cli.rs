//! The runner as a user meets it: a CSV for a good scene, exit code 2 and
//! the field's name for a bad one.

use std::path::PathBuf;
use std::process::Command;

fn rill() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rill"))
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rill-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn scene(name: &str) -> String {
    format!("{}/../../scenes/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn run_writes_a_time_series() {
    let out = temp("dam.csv");
    let st = rill()
        .args([
            "run",
            &scene("dam-break.json"),
            "--duration",
            "0.1",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("time_s,substeps,"), "{header}");
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 6, "0.1 s at 60 frames/s");
    let last: Vec<&str> = rows[5].split(',').collect();
    assert_eq!(last.len(), header.split(',').count());
    assert!((last[0].parse::<f64>().unwrap() - 0.1).abs() < 1e-6);
    assert_eq!(last[9], "1250", "particle count");
    // The scene's gauges at x = 0.25, 1 and 2 m: in the column, whose top
    // falls slower than free fall (1 − ½·g·t² = 0.951 m at 0.1 s); the
    // front, 0.5 m from the wall at the start, has not reached 1 or 2 m.
    assert!(
        header.ends_with(",surface_y_m_at_0.25,surface_y_m_at_1,surface_y_m_at_2"),
        "{header}"
    );
    let n = last.len();
    let top: f64 = last[n - 3].parse().unwrap();
    assert!((0.951..=1.0 + 1e-6).contains(&top), "column top {top} m");
    assert_eq!((last[n - 2], last[n - 1]), ("", ""));
}

fn refused(json: &str) -> (i32, String) {
    let path = temp("bad.json");
    std::fs::write(&path, json).unwrap();
    let o = rill()
        .args(["run", "--quiet", "--out"])
        .arg(temp("bad.csv"))
        .arg(&path)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn bad_scenes_exit_with_2_and_name_the_field() {
    let good = std::fs::read_to_string(scene("dam-break.json")).unwrap();
    let cases = [
        (
            good.replace("\"spacing\": 0.02", "\"spacing\": -0.02"),
            "fluid.spacing",
        ),
        (
            good.replace("\"spacing\": 0.02", "\"spacing\": \"fine\""),
            "fluid.spacing",
        ),
        (
            good.replace("\"method\": \"wcsph\"", "\"method\": \"flip\""),
            "solver.method",
        ),
        (
            good.replace("[2.5, 0.0], [2.5, 1.5]", "[2.5, 1.5], [2.5, 0.0]"),
            "containers[0].outline",
        ),
        (
            good.replace("\"viscosity\": 0.001", "\"viscosity\": 1e999"),
            "fluid.viscosity",
        ),
        ("{ not json".to_string(), "(scene)"),
    ];
    for (json, field) in cases {
        let (code, err) = refused(&json);
        assert_eq!(code, 2, "{field}: {err}");
        assert!(err.contains(field), "expected `{field}` in: {err}");
    }
}

#[test]
fn bad_options_exit_with_2() {
    let o = rill()
        .args(["run", &scene("dam-break.json"), "--solver", "magic"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let o = rill()
        .args(["run", &scene("dam-break.json"), "--duration", "-1"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

/// Regression: `--threads 20000` was accepted and stalled starting the
/// threads. Refused before anything is written.
#[test]
fn too_many_threads_are_refused_before_any_output() {
    let out = temp("threads.csv");
    let _ = std::fs::remove_file(&out);
    let o = rill()
        .args([
            "run",
            &scene("dam-break.json"),
            "--threads",
            "20000",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--threads: 20000 is out of range [0, 256]"),
        "{err}"
    );
    assert!(!out.exists(), "a refused run wrote {}", out.display());
    let o = rill()
        .args(["bench", "--threads", "1,999", "--particles", "1000"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn help_documents_every_option() {
    let o = rill().args(["run", "--help"]).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    for opt in [
        "--out",
        "--duration",
        "--solver",
        "--threads",
        "--quiet",
        "--snapshots",
        "--every",
    ] {
        assert!(text.contains(opt), "{opt} missing from help:\n{text}");
    }
}

/// Regression: `rill run` buffered its CSV, so a run stopped with Ctrl-C
/// left nothing, or a file cut off mid-row. Stopped after a second and a
/// half, the file now holds the header and every frame done, whole.
///
/// Ctrl-C and a kill end the process alike, running none of its code (it
/// has no handler), so the test kills it: SIGINT is ignored by a process
/// that a shell without job control started in the background, as a CI
/// runner may, and the run then went on for its hour.
#[test]
fn an_interrupted_run_leaves_the_frames_done() {
    let out = temp("interrupted.csv");
    let mut child = rill()
        .args([
            "run",
            &scene("dam-break.json"),
            "--duration",
            "3600",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    child.kill().unwrap();
    child.wait().unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.ends_with('\n'), "the file ends mid-row");
    let mut lines = text.lines();
    let header = lines.next().expect("no header");
    assert!(header.starts_with("time_s,substeps,"), "{header}");
    let columns = header.split(',').count();
    let rows: Vec<&str> = lines.collect();
    assert!(!rows.is_empty(), "no frame written in 1.5 s");
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.split(',').count(), columns, "row {k}: {r}");
        let t: f64 = r.split(',').next().unwrap().parse().unwrap();
        assert!(
            (t - (k + 1) as f64 / 60.0).abs() < 1e-4,
            "row {k} at t = {t}"
        );
    }
}

/// Regression: a 4,000,000-particle scene passed `rill check` with no word
/// of its cost, and its first frame took minutes. `check` now prints the
/// expected cost per frame, and a warning far from real time.
#[test]
fn check_estimates_the_cost_and_warns_far_from_real_time() {
    let path = temp("huge.json");
    std::fs::write(
        &path,
        r#"{
            "fluid": { "spacing": 0.001 },
            "solver": { "method": "dfsph" },
            "containers": [ { "outline": [[0, 0], [2.1, 0], [2.1, 2.1], [0, 2.1]] } ],
            "blocks": [ { "min": [0, 0], "max": [2, 2] } ]
        }"#,
    )
    .unwrap();
    let o = rill().arg("check").arg(&path).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("4000000 particles,"), "{text}");
    assert!(text.contains("estimated cost: about"), "{text}");
    assert!(
        text.contains("warning: this scene would run about"),
        "{text}"
    );
    // The dam break of the tests runs near real time: no warning.
    let o = rill()
        .arg("check")
        .arg(scene("dam-break.json"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("estimated cost") && !text.contains("warning"),
        "{text}"
    );
}

/// Rows of a snapshot CSV: id, x, y, vx, vy, density, pressure.
fn snapshot_rows(path: &std::path::Path) -> Vec<[f64; 7]> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("id,x_m,y_m,vx_m_per_s,vy_m_per_s,density_kg_per_m3,pressure_pa")
    );
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            v.try_into().unwrap()
        })
        .collect()
}

#[test]
fn snapshots_write_vtk_and_csv_at_the_asked_times() {
    let dir = temp("snaps");
    let _ = std::fs::remove_dir_all(&dir);
    let st = rill()
        .args([
            "run",
            &scene("dam-break.json"),
            "--duration",
            "0.1",
            "--every",
            "0.05",
            "--quiet",
        ])
        .args(["--out".as_ref(), temp("snaps.csv").as_os_str()])
        .args(["--snapshots".as_ref(), dir.as_os_str()])
        .status()
        .unwrap();
    assert!(st.success());
    // t = 0, 0.05 and 0.1 s (every 3 frames of 1/60 s).
    let pvd = std::fs::read_to_string(dir.join("snapshots.pvd")).unwrap();
    let times: Vec<f64> = pvd
        .split("timestep=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].parse().unwrap())
        .collect();
    assert_eq!(times.len(), 3, "{pvd}");
    for (t, want) in times.iter().zip([0.0, 0.05, 0.1]) {
        assert!((t - want).abs() < 1e-6, "{times:?}");
    }
    assert!(pvd.contains("file=\"snapshot_00002.vtp\""), "{pvd}");
    // The start: the block's 25 × 50 lattice at rest, inside 0.5 m × 1 m.
    let start = snapshot_rows(&dir.join("snapshot_00000.csv"));
    assert_eq!(start.len(), 1250);
    let mut ids: Vec<u64> = start.iter().map(|r| r[0] as u64).collect();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), 1250, "ids are unique");
    assert!(start.iter().all(|r| (0.0..=0.5).contains(&r[1])
        && (0.0..=1.0).contains(&r[2])
        && r[3] == 0.0
        && r[4] == 0.0));
    // 0.1 s later: water is nearly incompressible (median density within
    // 3 % of 1000 kg/m³); WCSPH's linear equation of state clamps pressure
    // at 0 and the column's weight has built some up. (Not ρgH yet: the
    // run starts from zero pressure, and 0.1 s is a few sound crossings.)
    let end = snapshot_rows(&dir.join("snapshot_00002.csv"));
    assert_eq!(end.len(), 1250);
    let mut rho: Vec<f64> = end.iter().map(|r| r[5]).collect();
    rho.sort_by(f64::total_cmp);
    let median = rho[rho.len() / 2];
    assert!((median - 1000.0).abs() < 30.0, "median density {median}");
    assert!(end.iter().all(|r| r[6].is_finite() && r[6] >= 0.0));
    assert!(end.iter().map(|r| r[6]).fold(0.0, f64::max) > 1000.0);
    // The VTK file holds the same particles with the same fields.
    let vtp = std::fs::read_to_string(dir.join("snapshot_00002.vtp")).unwrap();
    assert!(
        vtp.contains("<Piece NumberOfPoints=\"1250\" NumberOfVerts=\"1250\""),
        "{}",
        &vtp[..400]
    );
    for name in [
        "velocity",
        "density",
        "pressure",
        "id",
        "connectivity",
        "offsets",
        "TimeValue",
    ] {
        assert!(vtp.contains(&format!("Name=\"{name}\"")), "no {name}");
    }
    let first_pressure = vtp
        .split("Name=\"pressure\" format=\"ascii\">\n")
        .nth(1)
        .unwrap();
    let p0: f64 = first_pressure.lines().next().unwrap().parse().unwrap();
    assert_eq!(p0, end[0][6], "the .vtp and .csv agree");
}

#[test]
fn bad_snapshot_options_are_refused() {
    let run = |extra: &[&str]| {
        let o = rill()
            .args(["run", &scene("dam-break.json"), "--quiet"])
            .args(["--out".as_ref(), temp("snapbad.csv").as_os_str()])
            .args(extra)
            .output()
            .unwrap();
        (
            o.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let dir = temp("snapbad").to_string_lossy().into_owned();
    for every in ["0", "-1", "NaN", "inf", "0.001"] {
        let (code, err) = run(&["--duration", "0.1", "--snapshots", &dir, "--every", every]);
        assert_eq!(code, 2, "--every {every}: {err}");
        assert!(err.contains("--every"), "--every {every}: {err}");
    }
    // 3,600 s at one snapshot a frame: 216,001 files.
    let (code, err) = run(&[
        "--snapshots",
        &dir,
        "--every",
        "0.0166667",
        "--duration",
        "3600",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("more than 10000"), "{err}");
    // --every means nothing without --snapshots.
    let (code, err) = run(&["--duration", "0.1", "--every", "0.1"]);
    assert_eq!(code, 2, "{err}");
    // A file where the directory should be.
    let file = temp("snapfile");
    std::fs::write(&file, "x").unwrap();
    let (code, err) = run(&["--duration", "0.1", "--snapshots", &file.to_string_lossy()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--snapshots: cannot create"), "{err}");
}

/// Every probe of every container has its column (issue 14: "any number
/// of probes in any container"); in a tank at rest each reads about
/// ρg(h − y).
#[test]
fn every_probe_has_a_column() {
    let text = std::fs::read_to_string(scene("hydrostatic.json")).unwrap().replace(
        r#""outline": [[0.0, 0.0], [0.5, 0.0], [0.5, 0.8], [0.0, 0.8]]"#,
        r#""outline": [[0.0, 0.0], [0.5, 0.0], [0.5, 0.8], [0.0, 0.8]], "probes": [[0.25, 0.1], [0.25, 0.25], [0.25, 0.4]]"#,
    );
    assert!(text.contains("probes"));
    let (path, out) = (temp("probes.json"), temp("probes.csv"));
    std::fs::write(&path, text).unwrap();
    let st = rill()
        .args([
            "run",
            "--quiet",
            "--duration",
            "4",
            "--solver",
            "dfsph",
            "--out",
        ])
        .arg(&out)
        .arg(&path)
        .status()
        .unwrap();
    assert!(st.success());
    let csv = std::fs::read_to_string(&out).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let last: Vec<&str> = csv.lines().last().unwrap().split(',').collect();
    let col = |name: &str| -> f64 {
        let k = header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name}"));
        last[k].parse().unwrap()
    };
    // At rest, one blob holding every particle.
    assert_eq!(col("blobs"), 1.0);
    // hydrostatic.json's spacing.
    let dx = 0.025;
    let (area, n) = (col("largest_blob_area_m2"), col("particles"));
    assert!(
        (area - n * dx * dx).abs() < 1e-6 * area,
        "{area} m² for {n} particles"
    );
    // 0.5 m of water (the fill level column says how much exactly).
    let h = col("fill_level_m");
    for (name, y) in [
        ("probe_pressure_pa", 0.1),
        ("probe_pa_c0_1", 0.25),
        ("probe_pa_c0_2", 0.4),
    ] {
        let (p, want) = (col(name), 1000.0 * 9.81 * (h - y));
        assert!(
            (p - want).abs() < 0.1 * want,
            "{name}: {p} Pa against ρg(h − y) = {want} Pa"
        );
    }
}
