//! The report's selective assembly (section 10) and the workbook's `assembly` sheet: the
//! same pairs and figures as `assemble --json` and `assemble --plan --json` for the
//! review's `[assembly]`, a strut's id as inert text however hostile.

use super::report::bin;
use scraper::{Html, Selector};
use serde_json::Value;

const HOSTILE: &str = "<img src=x onerror=alert(1)>\"&";

fn run(args: &[&str]) -> Value {
    let o = bin().args(args).output().unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn the_reports_assembly_section_and_sheet_hold_what_assemble_prints() {
    use calamine::{Data, Reader, Xlsx};
    let dir = tempfile::tempdir().unwrap();
    let mut struts = "id,chain,deviation_um\n".to_string();
    for i in 0..9 {
        let id = if i == 4 {
            format!("\"{}\"", HOSTILE.replace('"', "\"\""))
        } else {
            format!("A{i}")
        };
        struts.push_str(&format!("{id},12,{}\n", ((i * 5 % 9) as f64 - 4.0) * 0.3));
    }
    for i in 0..4 {
        struts.push_str(&format!("B{i},3,{}\n", (i as f64 - 1.5) * 0.2));
    }
    std::fs::write(dir.path().join("struts.csv"), struts).unwrap();
    let review = dir.path().join("r.toml");
    std::fs::write(
        &review,
        "[review]\nname = \"assembly\"\n\n[assembly]\nstruts = \"struts.csv\"\nobjective = \"max\"\nbatch = 12\nspares = 0.25\n",
    )
    .unwrap();
    let r = review.to_str().unwrap();
    let (html, xlsx) = (dir.path().join("r.html"), dir.path().join("r.xlsx"));
    let j = run(&[
        "report",
        "--review",
        r,
        "--out",
        html.to_str().unwrap(),
        "--xlsx",
        xlsx.to_str().unwrap(),
        "--grid",
        "24x14",
        "--samples",
        "200",
        "--frames",
        "3",
        "--json",
    ]);
    assert!(
        j["sections"]
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s == "assembly"),
        "{}",
        j["sections"]
    );
    let want = run(&[
        "--review",
        r,
        "assemble",
        "--samples",
        "200",
        "--seed",
        "0",
        "--json",
    ]);
    let plan = run(&["--review", r, "assemble", "--plan", "--json"]);
    let doc = Html::parse_document(&std::fs::read_to_string(&html).unwrap());
    let sel = |s: &str| Selector::parse(s).unwrap();
    let section = doc.select(&sel("section#assembly")).next().unwrap();
    // The hostile id is text: no element came of it.
    assert_eq!(section.select(&sel("img")).count(), 0);
    assert!(section.text().collect::<String>().contains(HOSTILE));
    // Every pair as assemble has it, number for number.
    let rows: Vec<Vec<String>> = section
        .select(&sel("table#assembly-pairs tr"))
        .skip(1)
        .map(|tr| {
            tr.select(&sel("td"))
                .map(|td| {
                    td.value()
                        .attr("data-value")
                        .map_or_else(|| td.text().collect(), String::from)
                })
                .collect()
        })
        .collect();
    let pairs: Vec<&Value> = want["machines"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|m| m["pairs"].as_array().unwrap())
        .collect();
    assert_eq!(rows.len(), pairs.len());
    assert_eq!(pairs.len(), 6, "two machines");
    for (row, p) in rows.iter().zip(&pairs) {
        assert_eq!(row[2], p["struts"][0].as_str().unwrap());
        assert_eq!(row[3], p["struts"][1].as_str().unwrap());
        assert_eq!(
            row[4].parse::<f64>().unwrap(),
            p["dld_um"].as_f64().unwrap()
        );
        assert_eq!(
            row[5].parse::<f64>().unwrap(),
            p["dla_um"].as_f64().unwrap()
        );
    }
    // Each machine's accuracy and yield.
    let machines: Vec<Vec<f64>> = section
        .select(&sel("table#assembly-machines tr"))
        .skip(1)
        .map(|tr| {
            tr.select(&sel("td[data-value]"))
                .map(|td| td.value().attr("data-value").unwrap().parse().unwrap())
                .collect()
        })
        .collect();
    for (m, w) in machines.iter().zip(want["machines"].as_array().unwrap()) {
        assert_eq!(m[0], w["rms_alpha_worst_urad"].as_f64().unwrap());
        assert_eq!(m[1], w["rms_phi_worst_urad"].as_f64().unwrap());
        assert_eq!(m[2], w["yield"].as_f64().unwrap());
    }
    // The plan's loosening.
    let plan_cells: Vec<f64> = section
        .select(&sel("table#assembly-plan td[data-value]"))
        .map(|td| td.value().attr("data-value").unwrap().parse().unwrap())
        .collect();
    assert_eq!(plan_cells[3], plan["dld12"]["loosening"].as_f64().unwrap());
    assert_eq!(
        section.select(&sel("table#assembly-loosening tr")).count(),
        6
    );
    assert_eq!(
        section.select(&sel("svg")).count(),
        2,
        "the Δld chart and the curve"
    );
    // The sheet: the pairs, the machines' figures, the loosening table.
    let mut book: Xlsx<_> = calamine::open_workbook(&xlsx).unwrap();
    let sheet = book.worksheet_range("assembly").unwrap();
    let cells: Vec<Vec<Data>> = sheet.rows().map(|r| r.to_vec()).collect();
    let pair_rows: Vec<&Vec<Data>> = cells
        .iter()
        .filter(|r| r[0] == Data::String("pair".into()))
        .collect();
    assert_eq!(pair_rows.len(), 6);
    assert!(
        pair_rows
            .iter()
            .any(|r| r[3] == Data::String(HOSTILE.into()) || r[4] == Data::String(HOSTILE.into()))
    );
    assert_eq!(
        pair_rows[0][5],
        Data::Float(pairs[0]["dld_um"].as_f64().unwrap())
    );
    let loosening = cells
        .iter()
        .filter(|r| r[0] == Data::String("loosening".into()))
        .count();
    assert_eq!(loosening, 15);
}
