//! `fullcircle assemble` (docs/cli.md "assemble"): the JSON of both modes, the
//! pairs file, a review's `[assembly]` as the defaults, and bad input.

use super::cli::{fails, json, run};
use serde_json::Value;
use std::path::Path;

/// 26 chain-12 and 13 chain-3 struts (6 machines, two and one left over), lengths in mm
/// with a quoted id.
fn struts_file(dir: &Path) -> std::path::PathBuf {
    let mut text = "id,chain,length_mm\n".to_string();
    for i in 0..26 {
        let d = ((i * 37 % 26) as f64 - 12.5) * 0.4e-3;
        let id = if i == 3 {
            "\"S12, #3\"".to_string()
        } else {
            format!("S12-{i}")
        };
        text.push_str(&format!("{id},12,{}\n", 425.0 + d));
    }
    for i in 0..13 {
        let d = ((i * 5 % 13) as f64 - 6.0) * 0.5e-3;
        text.push_str(&format!("S3-{i},3,{}\n", 325.0 + d));
    }
    let p = dir.join("struts.csv");
    std::fs::write(&p, text).unwrap();
    p
}

fn ids(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn assemble_prints_the_machines_pairs_and_both_assemblies_and_writes_the_pairs() {
    let dir = tempfile::tempdir().unwrap();
    let struts = struts_file(dir.path());
    let out = dir.path().join("pairs.csv");
    let s = struts.to_str().unwrap();
    let j = json(&[
        "assemble",
        "--struts",
        s,
        "--samples",
        "0",
        "--grid",
        "12x7",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(j["objective"], "rss");
    let machines = j["machines"].as_array().unwrap();
    assert_eq!(machines.len(), 6);
    assert_eq!(ids(&j["unused"]).len(), 3);
    let mut seen = ids(&j["unused"]);
    for (k, m) in machines.iter().enumerate() {
        assert_eq!(m["machine"], k + 1);
        let pairs = m["pairs"].as_array().unwrap();
        assert_eq!(
            pairs
                .iter()
                .map(|p| p["chain"].as_u64().unwrap())
                .collect::<Vec<_>>(),
            [1, 2, 3]
        );
        for p in pairs {
            seen.extend(ids(&p["struts"]));
            assert!(p["dld_um"].as_f64().unwrap().is_finite());
            assert!(p["dla_um"].as_f64().unwrap().is_finite());
        }
        assert!(m["rms_alpha_worst_urad"].as_f64().unwrap() > 0.0);
        assert!(m["rms_phi_worst_urad"].as_f64().unwrap() > 0.0);
        assert!(m["yield"].is_null(), "--samples 0: no Monte Carlo");
    }
    // Every strut once.
    seen.sort();
    let before = seen.len();
    seen.dedup();
    assert_eq!((before, seen.len()), (39, 39));
    assert!(seen.contains(&"S12, #3".to_string()));
    let value = &j["objective_value"];
    let file = &j["file_order"]["objective_value"];
    assert!(value["chain12"].as_f64().unwrap() < file["chain12"].as_f64().unwrap());
    assert!(value["chain3"].as_f64().unwrap() < file["chain3"].as_f64().unwrap());
    assert_eq!(j["file_order"]["machines"].as_array().unwrap().len(), 6);
    // The pairs file: a row per pair, the same ids and numbers as the JSON.
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("machine,chain,strut_a,strut_b,dld_um,dla_um")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 18);
    assert!(text.contains("\"S12, #3\""), "{text}");
    for (row, pair) in rows.iter().zip(
        machines
            .iter()
            .flat_map(|m| m["pairs"].as_array().unwrap().iter().map(move |p| (m, p))),
    ) {
        let (m, p) = pair;
        let cells: Vec<String> = row
            .replace("\"S12, #3\"", "S12; #3")
            .split(',')
            .map(|c| c.replace("S12; #3", "S12, #3"))
            .collect();
        assert_eq!(cells[0], m["machine"].to_string());
        assert_eq!(cells[1], p["chain"].to_string());
        assert_eq!(cells[2..4], ids(&p["struts"])[..]);
        assert_eq!(
            cells[4].parse::<f64>().unwrap(),
            p["dld_um"].as_f64().unwrap()
        );
        assert_eq!(
            cells[5].parse::<f64>().unwrap(),
            p["dla_um"].as_f64().unwrap()
        );
    }
    // The max objective's value is the largest |Δld| of the chosen pairs.
    let m = json(&[
        "assemble",
        "--struts",
        s,
        "--samples",
        "0",
        "--grid",
        "12x7",
        "--objective",
        "max",
        "--machines",
        "2",
        "--json",
    ]);
    assert_eq!(m["machines"].as_array().unwrap().len(), 2);
    let largest = m["machines"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|x| x["pairs"].as_array().unwrap().clone())
        .filter(|p| p["chain"] != 3)
        .map(|p| p["dld_um"].as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    assert!((m["objective_value"]["chain12"].as_f64().unwrap() - largest).abs() < 1e-9);
}

#[test]
fn the_plan_prints_both_types_the_position_error_and_the_table() {
    let j = json(&[
        "assemble",
        "--plan",
        "--batches",
        "400",
        "--spares",
        "1/6",
        "--json",
    ]);
    assert_eq!(j["batch"], 24);
    assert!((j["spares"].as_f64().unwrap() - 1.0 / 6.0).abs() < 1e-15);
    for kind in ["dld12", "dld3"] {
        let k = &j[kind];
        let l = k["loosening"].as_f64().unwrap();
        assert!((9.0..15.0).contains(&l), "{kind}: {l}");
        let ratio = k["strut_sigma_matched_um"].as_f64().unwrap()
            / k["strut_sigma_random_um"].as_f64().unwrap();
        assert!((ratio - l).abs() < 1e-12);
    }
    let p = &j["position"];
    assert!(
        p["rms_r_worst_um_matched"].as_f64().unwrap()
            > p["rms_r_worst_um_random"].as_f64().unwrap()
    );
    let table = j["table"].as_array().unwrap();
    assert_eq!(table.len(), 15);
    // More spares, more loosening; a larger batch, more loosening.
    let cell = |b: u64, f: usize| {
        table.iter().filter(|c| c["batch"] == b).nth(f).unwrap()["loosening12"]
            .as_f64()
            .unwrap()
    };
    assert!(cell(24, 0) < cell(24, 1) && cell(24, 1) < cell(24, 2));
    assert!(cell(12, 1) < cell(24, 1) && cell(24, 1) < cell(96, 1));
}

#[test]
fn a_reviews_assembly_table_gives_the_defaults_and_flags_win() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("data")).unwrap();
    let struts = struts_file(&dir.path().join("data"));
    assert!(struts.exists());
    let review = dir.path().join("r.toml");
    std::fs::write(
        &review,
        "[review]\nname = \"r\"\n\n[assembly]\nstruts = \"data/struts.csv\"\nmachines = 2\nobjective = \"max\"\nbatch = 12\nspares = 0.0\n",
    )
    .unwrap();
    let r = review.to_str().unwrap();
    let j = json(&[
        "--review",
        r,
        "assemble",
        "--samples",
        "0",
        "--grid",
        "8x5",
        "--json",
    ]);
    assert_eq!(j["objective"], "max");
    assert_eq!(j["machines"].as_array().unwrap().len(), 2);
    let j = json(&[
        "--review",
        r,
        "assemble",
        "--samples",
        "0",
        "--grid",
        "8x5",
        "--objective",
        "rss",
        "--machines",
        "3",
        "--json",
    ]);
    assert_eq!(j["objective"], "rss");
    assert_eq!(j["machines"].as_array().unwrap().len(), 3);
    let p = json(&[
        "--review",
        r,
        "assemble",
        "--plan",
        "--batches",
        "200",
        "--json",
    ]);
    assert_eq!(
        (p["batch"].as_u64(), p["spares"].as_f64()),
        (Some(12), Some(0.0))
    );
    // A review whose struts file is missing is refused, naming the key.
    std::fs::remove_file(&struts).unwrap();
    fails(&["--review", r, "assemble"], "assembly.struts");
}

#[test]
fn bad_assembly_input_is_one_line_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let unknown = file("u.csv", "id,chain,deviation_um\na,12,1\nb,4,2\n");
    fails(
        &["assemble", "--struts", &unknown],
        "strut 'b': chain '4' is unknown",
    );
    let twice = file("d.csv", "id,chain,deviation_um\na,12,1\na,12,2\n");
    fails(&["assemble", "--struts", &twice], "id 'a' twice");
    let few = file("f.csv", "id,chain,deviation_um\na,12,1\nb,12,2\nc,3,1\n");
    fails(
        &["assemble", "--struts", &few],
        "2 chain-12 and 1 chain-3 struts: one machine needs 4 chain-12 and 2 chain-3 struts",
    );
    let nan = file("n.csv", "id,chain,length_mm\na,12,nan\n");
    fails(
        &["assemble", "--struts", &nan],
        "length_mm 'nan' is not a finite number",
    );
    let unit = file("w.csv", "id,chain,deviation_um\na,12,1500\n");
    fails(
        &["assemble", "--struts", &unit],
        "beyond ±1 mm (deviation_um is in µm: a wrong unit?)",
    );
    let good = struts_file(dir.path());
    let good = good.to_str().unwrap();
    fails(
        &["assemble", "--struts", good, "--machines", "7"],
        "--machines 7: the file's 26 chain-12 and 13 chain-3 struts build at most 6",
    );
    fails(
        &["assemble", "--struts", good, "--objective", "best"],
        "--objective 'best'",
    );
    fails(
        &["assemble", "--plan", "--spares", "0.95"],
        "--spares 0.95: the share of spare struts must be in [0, 0.9]",
    );
    fails(&["assemble", "--plan", "--spares", "-0.1"], "--spares -0.1");
    fails(
        &["assemble", "--plan", "--batch", "1"],
        "--batch 1: a batch holds 2 to 10,000 struts",
    );
    fails(&["assemble", "--plan", "--batch", "10001"], "--batch 10001");
    fails(
        &["assemble", "--struts", good, "--batch", "6"],
        "--batch is a setting of the plan",
    );
    fails(&["assemble"], "give --struts FILE.csv");
    fails(
        &["assemble", "--plan", "--machines", "2"],
        "--machines is a setting of an assembly of measured struts",
    );
    fails(
        &["assemble", "--plan", "--out", "x.csv"],
        "--out is a setting of an assembly",
    );
    fails(
        &["assemble", "--struts", good, "--batches", "10"],
        "--batches is a setting of the plan",
    );
    fails(
        &["assemble", "--plan", "--batch", "6", "--batches", "30000"],
        "(the table's batches of 96)",
    );
    let corr = file("c.toml", "[correlation]\nwithin_kind = 0.5\n");
    fails(
        &["--correlation", &corr, "assemble", "--plan"],
        "assemble treats the error sources as independent",
    );
    // A review's machine count is named as the review's, not a flag.
    let review = file(
        "r.toml",
        &format!("[review]\nname = \"r\"\n\n[assembly]\nstruts = \"{good}\"\nmachines = 9\n"),
    );
    fails(
        &["--review", &review, "assemble"],
        "--review: assembly.machines 9: the file's",
    );
    // A review whose plan would be too big with the default batches still opens.
    let big = file(
        "b.toml",
        "[review]\nname = \"r\"\n\n[assembly]\nbatch = 5000\n",
    );
    assert!(
        run(&["--review", &big, "ik", "--pose", "400,0,100"])
            .status
            .success()
    );
    // Nothing is written when the run fails.
    let out = dir.path().join("pairs.csv");
    let o = run(&[
        "assemble",
        "--struts",
        &unit,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success() && !out.exists());
}
