//! Data in, exactly (docs/cli.md "Reading files"): the one delimited reader turns each
//! file an instrument or a spreadsheet writes into the right numbers or into one clear
//! line naming the line and the column; the bounded reader stops pipes and devices at the
//! limit.

use fullcircle_core::analysis::distributions::parse_parts;
use fullcircle_core::calibration::io::{self, Layout, UncertaintyUnit};
use fullcircle_core::delimited;

const H: &str = "phi1_deg,phi2_deg,phi3_deg,x_mm,y_mm,z_mm";

/// Two rows of plain measurements, as the contract writes them.
fn plain() -> Vec<[f64; 6]> {
    vec![
        [90.0, 270.0, 45.0, 500.0, 0.0, 100.0],
        [91.5, 271.25, 46.0, 501.5, 1.25, 99.5],
    ]
}

/// The rows read, as the six numbers in the file's units (degrees, mm).
fn six(p: &io::Parsed) -> Vec<[f64; 6]> {
    p.rows
        .iter()
        .map(|m| {
            let d = m.motors.map(f64::to_degrees);
            [d[0], d[1], d[2], m.p_mm[0], m.p_mm[1], m.p_mm[2]]
        })
        .collect()
}

fn close(a: &[[f64; 6]], b: &[[f64; 6]]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.iter().zip(y).all(|(u, v)| (u - v).abs() < 1e-9))
}

fn read(text: &str) -> Result<io::Parsed, String> {
    io::parse_measurements(text, &Layout::default())
}

#[test]
fn a_quoted_field_may_hold_the_delimiter_quotes_and_newlines() {
    // The last column is a note with a comma, a quoted quote and a line break.
    let text = format!(
        "{H},note\n90,270,45,500,0,100,\"pose 3, checked\"\n91.5,271.25,46,501.5,1.25,99.5,\"said \"\"ok\"\"\nand moved on\"\n"
    );
    let p = read(&text).unwrap();
    assert!(close(&six(&p), &plain()));
    assert_eq!(p.ignored_columns, ["note"]);
    let t = delimited::read(&text, 10).unwrap();
    assert_eq!(t.rows[0].fields[6], "pose 3, checked");
    assert_eq!(t.rows[1].fields[6], "said \"ok\"\nand moved on");
}

#[test]
fn a_quoted_number_with_a_comma_is_refused_not_split() {
    // On 7656c81 this read as x = 300.001, y = 5, z = … silently.
    let text = format!("{H}\n90,270,45,\"300.001,5\",0,100\n91,271,46,501,1,99\n");
    let e = read(&text).unwrap_err();
    assert!(
        e.contains("line 2 (row 1): x_mm '300.001,5'") && e.contains("a comma in a number"),
        "{e}"
    );
    assert!(!e.contains('\n'));
}

#[test]
fn a_malformed_quote_is_refused_naming_the_line_and_the_column() {
    for (text, says) in [
        (
            format!("{H}\n90,270,45,\"500,0,100\n91,271,46,501,1,99\n"),
            "line 2, column 4: the quote opened here is never closed",
        ),
        (
            format!("{H}\n90,270,45,50\"0,0,100\n91,271,46,501,1,99\n"),
            "line 2, column 4: a quote inside an unquoted field",
        ),
        (
            format!("{H}\n90,270,45,\"500\"1,0,100\n91,271,46,501,1,99\n"),
            "line 2, column 4: text after the closing quote",
        ),
    ] {
        let e = read(&text).unwrap_err();
        assert!(e.contains(says), "{text:?}: {e}");
        assert!(!e.contains('\n'));
    }
}

#[test]
fn a_bom_crlf_comments_blank_rows_and_rows_of_delimiters_are_skipped() {
    let text = format!(
        "\u{feff}# exported by the tracker\r\n{H}\r\n\r\n# first pose\r\n90,270,45,500,0,100\r\n,,,,,\r\n  \r\n91.5,271.25,46,501.5,1.25,99.5\r\n# end\r\n"
    );
    let p = read(&text).unwrap();
    assert!(close(&six(&p), &plain()));
    // A spreadsheet's semicolon export: trailing empty columns and `;;;;` rows.
    let text = "phi1_deg;phi2_deg;phi3_deg;x_mm;y_mm;z_mm;;\n90;270;45;500;0;100;;\n91,5;271,25;46;501,5;1,25;99,5;;\n;;;;;;;\n;;;;;;;\n";
    let p = read(text).unwrap();
    assert!(close(&six(&p), &plain()));
    assert!(p.ignored_columns.is_empty());
    // A value beyond the header is no trailing empty column.
    let e = read(&format!("{H}\n90,270,45,500,0,100,7\n91,271,46,501,1,99\n")).unwrap_err();
    assert!(e.contains("line 2 (row 1): 7 fields, expected 6"), "{e}");
}

#[test]
fn one_decimal_mark_a_file_and_no_thousands_separators() {
    // With `;` a decimal comma reads as a point …
    let semi =
        "phi1_deg;phi2_deg;phi3_deg;x_mm;y_mm;z_mm\n90;270;45;500,25;0;100\n91;271;46;501;1;99\n";
    assert_eq!(read(semi).unwrap().rows[0].p_mm[0], 500.25);
    // … and a tab file too, but a file mixing the two marks is refused naming the line.
    let mixed =
        "phi1_deg;phi2_deg;phi3_deg;x_mm;y_mm;z_mm\n90;270;45;1,234;0;100\n91;271;46;1.234;1;99\n";
    let e = read(mixed).unwrap_err();
    assert!(
        e.contains(
            "line 3 (row 2): x_mm '1.234': a decimal point where line 2 has a decimal comma"
        ),
        "{e}"
    );
    for (text, column) in [
        (format!("{H}\n90,270,45,\"1,234.5\",0,100\n91,271,46,501,1,99\n"), "x_mm '1,234.5'"),
        (
            "phi1_deg;phi2_deg;phi3_deg;x_mm;y_mm;z_mm\n90;270;45;1.234,5;0;100\n91;271;46;501;1;99\n".to_string(),
            "x_mm '1.234,5'",
        ),
        (format!("{H}\n90,270,45,1 234,0,100\n91,271,46,501,1,99\n"), "x_mm '1 234'"),
        (format!("{H}\n90,270,45,1.234.567,0,100\n91,271,46,501,1,99\n"), "x_mm '1.234.567'"),
    ] {
        let e = read(&text).unwrap_err();
        assert!(
            e.contains(column) && e.contains("thousands separator"),
            "{text:?}: {e}"
        );
    }
    for (v, says) in [
        ("inf", "not a finite"),
        ("NaN", "not a finite"),
        ("abc", "not a number"),
    ] {
        let e = read(&format!("{H}\n90,270,45,{v},0,100\n91,271,46,501,1,99\n")).unwrap_err();
        assert!(
            e.contains(&format!("x_mm '{v}'")) && e.contains(says),
            "{e}"
        );
    }
}

#[test]
fn duplicate_ids_are_refused_naming_both_lines() {
    let text = format!("{H},id\n90,270,45,500,0,100,P1\n# re-measured\n91,271,46,501,1,99,P1\n");
    let e = read(&text).unwrap_err();
    assert!(e.contains("line 4: the id 'P1' is also on line 2"), "{e}");
}

#[test]
fn uncertainties_carry_their_unit() {
    let row2 = "91,271,46,501,1,99";
    let um = read(&format!("{H},u_um\n90,270,45,500,0,100,2\n{row2},3\n")).unwrap();
    assert_eq!(um.rows[0].u_um, Some([2.0; 3]));
    // u_mm is in millimetres: 0.002 mm is 2 µm.
    let mm = read(&format!(
        "{H},u_mm\n90,270,45,500,0,100,0.002\n{row2},0.003\n"
    ))
    .unwrap();
    let u = mm.rows[0].u_um.unwrap();
    assert!((u[0] - 2.0).abs() < 1e-12, "{u:?}");
    let axes = read(&format!(
        "{H},ux_mm,uy_mm,uz_mm\n90,270,45,500,0,100,0.001,0.002,0.003\n{row2},1e-3,1e-3,1e-3\n"
    ))
    .unwrap();
    let u = axes.rows[0].u_um.unwrap();
    assert!(
        (u[0] - 1.0).abs() < 1e-12 && (u[2] - 3.0).abs() < 1e-12,
        "{u:?}"
    );
    // A mapped column is in µm unless --u-unit says otherwise.
    let text = format!("{H},sigma\n90,270,45,500,0,100,0.002\n{row2},0.002\n");
    let mut layout = Layout {
        columns: Layout::parse_columns("u=sigma").unwrap(),
        ..Layout::default()
    };
    assert_eq!(
        io::parse_measurements(&text, &layout).unwrap().rows[0].u_um,
        Some([0.002; 3])
    );
    layout.u_unit = UncertaintyUnit::Mm;
    let u = io::parse_measurements(&text, &layout).unwrap().rows[0]
        .u_um
        .unwrap();
    assert!((u[0] - 2.0).abs() < 1e-12, "{u:?}");
}

#[test]
fn a_file_of_the_contracts_own_header_is_read_as_such_whatever_the_mapping() {
    // The fit's file is an instrument's export in metres; the held-out one is standard.
    let layout = Layout {
        columns: Layout::parse_columns("phi1=J1,phi2=J2,phi3=J3,x=X,y=Y,z=Z").unwrap(),
        length_unit: io::LengthUnit::M,
        ..Layout::default()
    };
    let standard = format!("{H}\n90,270,45,500,0,100\n91.5,271.25,46,501.5,1.25,99.5\n");
    let p = io::parse_measurements(&standard, &layout).unwrap();
    assert!(close(&six(&p), &plain()), "read in metres: {:?}", six(&p));
    let foreign = "J1,J2,J3,X,Y,Z\n90,270,45,0.5,0,0.1\n91.5,271.25,46,0.5015,0.00125,0.0995\n";
    let p = io::parse_measurements(foreign, &layout).unwrap();
    assert!(close(&six(&p), &plain()));
}

#[test]
fn the_preview_and_the_parts_go_through_the_same_reader() {
    let text = "\u{feff}# export\nJ1;J2;\"X; m\"\n1,5;2;\"3\"\n";
    let p = io::preview(text, 5);
    assert_eq!(p.columns, ["J1", "J2", "X; m"]);
    assert_eq!(p.rows, [["1,5", "2", "3"]]);
    let parts = "\u{feff}# batch 7\r\nid;deviation\r\nA1;-1,5\r\nA2;2,25\r\n;;\r\n";
    assert_eq!(parse_parts(parts).unwrap(), [-1.5, 2.25]);
    let e = parse_parts("deviation\n1\n\"2\n").unwrap_err();
    assert!(
        e.contains("line 3, column 1: the quote opened here is never closed"),
        "{e}"
    );
    let e = parse_parts("deviation\n1\n1 000\n").unwrap_err();
    assert!(e.contains("line 3 (row 2): deviation '1 000'"), "{e}");
}

#[cfg(unix)]
#[test]
fn a_fifo_and_a_device_stop_at_the_limit() {
    // /dev/zero's size reads as 0: the limit is on what is read.
    let e = io::read_file(std::path::Path::new("/dev/zero")).unwrap_err();
    assert!(e.contains("more than 16 MiB"), "{e}");
    let e = fullcircle_core::files::read_text(
        std::path::Path::new("/dev/zero"),
        fullcircle_core::files::INPUT_LIMIT,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("more than 4 MiB"), "{e}");
    // A FIFO whose writer never stops.
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("endless.csv");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        panic!("mkfifo is needed for this test");
    }
    let path = fifo.clone();
    let writer = std::thread::spawn(move || {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
        let line = format!("{H}\n").into_bytes();
        // Until the reader closes its end (a broken pipe ends the loop).
        while f.write_all(&line).is_ok() {}
    });
    let e = io::read_file(&fifo).unwrap_err();
    assert!(e.contains("more than 16 MiB"), "{e}");
    writer.join().unwrap();
}

#[test]
fn crlf_files_name_the_right_line() {
    // A Windows export: every message names the line the row is on.
    let text = format!("# tracker\r\n{H}\r\n90,270,45,500,0,100\r\n\r\n91,271,46,x,1,99\r\n");
    let e = read(&text).unwrap_err();
    assert!(e.contains("line 5 (row 2): x_mm 'x'"), "{e}");
    let text = format!("{H},id\r\n90,270,45,500,0,100,A\r\n# again\r\n91,271,46,501,1,99,A\r\n");
    let e = read(&text).unwrap_err();
    assert!(e.contains("line 4: the id 'A' is also on line 2"), "{e}");
    let text = format!("{H}\r\n90,270,45,500,0,100\r\n91,271,46,501,1\r\n");
    let e = read(&text).unwrap_err();
    assert!(e.contains("line 3 (row 2): 5 fields"), "{e}");
}

#[test]
fn tab_files_take_a_decimal_comma_and_comments_may_be_indented() {
    let text = "  # indented note\nphi1_deg\tphi2_deg\tphi3_deg\tx_mm\ty_mm\tz_mm\n90\t270\t45\t500,25\t0\t100\n   # another\n91\t271\t46\t501\t1\t99\n";
    let p = read(text).unwrap();
    assert_eq!(p.rows[0].p_mm[0], 500.25);
    assert_eq!(p.rows.len(), 2);
}

#[test]
fn a_quoted_first_field_and_a_quoted_delimiter_in_the_header_are_read() {
    // `#` after a quoted first field is data, not a comment; `;` inside a quoted header
    // name does not make the file `;`-separated.
    let text = format!(
        "\"id\",\"note; x\",{H}\n\"P1\",#a,90,270,45,500,0,100\n\"P2\",\"x\ny\",91,271,46,501,1,99\n"
    );
    let p = read(&text).unwrap();
    assert_eq!(p.ids, ["P1", "P2"]);
    assert_eq!(p.ignored_columns, ["note; x"]);
    let t = delimited::read(&text, 10).unwrap();
    assert_eq!(t.rows[0].fields[1], "#a");
    assert_eq!(t.rows[1].fields[1], "x\ny");
    // A quote after spaces is not a quoted field (the csv crate would read it literally).
    let e = read(&format!(
        "{H}\n  \"90\",270,45,500,0,100\n91,271,46,501,1,99\n"
    ))
    .unwrap_err();
    assert!(
        e.contains("line 2, column 1: a quote inside an unquoted field"),
        "{e}"
    );
}

#[test]
fn a_preview_shows_a_file_whose_later_rows_are_wrong() {
    let mut text = format!("{H}\n90,270,45,500,0,100\n");
    for _ in 0..100 {
        text.push_str("91,271,46,501,1,99\n");
    }
    text.push_str("1,2,\"3\n");
    let p = io::preview(&text, 5);
    assert_eq!(p.columns.len(), 6);
    assert_eq!(p.rows.len(), 5);
    // Loading it says why.
    assert!(read(&text).unwrap_err().contains("never closed"));
}

#[test]
fn a_quoted_field_after_an_indented_comment_line_is_read() {
    // The spaces before an indented comment's `#` belong to that line: the next line's
    // first field may be quoted.
    let text = "id,note\n  # indented comment\n\"p1\",\"ok\"\n";
    let t = delimited::read(text, 10).unwrap();
    assert_eq!(t.rows.len(), 1);
    assert_eq!(t.rows[0].fields[0], "p1");
    assert_eq!(t.rows[0].fields[1], "ok");
}
