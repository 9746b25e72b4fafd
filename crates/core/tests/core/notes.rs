//! Review notes (docs/cli.md "Review mark-up"): every field and anchor kind read back as
//! written, a part's pin placed by the part's frame at every configuration, and each bad
//! note refused in one line naming its id and field.

use fullcircle_core::clearance::Solid;
use fullcircle_core::design::Design;
use fullcircle_core::kinematics::{self, MotorAngles, Vec3};
use fullcircle_core::mesh::frames::frame;
use fullcircle_core::notes::{Anchor, NoteStatus};
use fullcircle_core::review::Review;
use fullcircle_core::view::{View, ViewPreset};
use std::path::Path;

const BOOKMARKS: &str = "[[configuration]]\nname = \"outer top\"\nangles_deg = [95.0, 325.0, 65.0]\n\n\
                         [[configuration]]\nname = \"inner\"\npose_mm = [300.0, 20.0, 10.0]\n\n";

fn parse(notes: &str) -> Result<Review, String> {
    let text = format!("[review]\nname = \"notes\"\n\n{BOOKMARKS}{notes}");
    Review::parse(&text, "r.toml", Path::new(".")).map_err(|e| e.to_string())
}

#[test]
fn notes_of_every_anchor_read_and_write_back_as_they_were() {
    let r = parse(
        "[[note]]\nid = \"n1\"\ntext = \"bracket 3 mm from strut 3.1 here\\nsecond line \\\"quoted\\\"\"\n\
         author = \"M. Reviewer\"\nstatus = \"open\"\ncreated = \"2026-12-23T15:04:05Z\"\n\
         part = \"chain3.strut_1\"\nat_mm = [0.0, 0.0, 160.0]\nconfiguration = \"outer top\"\n\
         [note.view]\nyaw_deg = 30.0\npitch_deg = 20.0\ndistance_mm = 1800.0\ntarget_mm = [0.0, 0.0, 100.0]\n\n\
         [[note]]\nid = \"n2\"\ntext = \"check the joint angle\"\nstatus = \"resolved\"\n\
         created = \"2026-12-24T01:02:03.5+01:00\"\npoint_mm = [400.0, 20.0, 90.0]\nview = \"top\"\n\n\
         [[note]]\nid = \"n3\"\nnode = [650.0, 200.0]\n",
    )
    .unwrap();
    assert_eq!(r.notes.len(), 3);
    let n1 = &r.notes[0];
    assert_eq!(n1.id, "n1");
    assert!(n1.text.contains("second line \"quoted\""));
    assert_eq!(n1.author, "M. Reviewer");
    assert_eq!(n1.status, NoteStatus::Open);
    assert_eq!(
        n1.anchor,
        Anchor::Part {
            solid: Solid::Strut(2, 0),
            at_mm: [0.0, 0.0, 160.0]
        }
    );
    assert_eq!(n1.configuration.as_deref(), Some("outer top"));
    assert!(matches!(n1.view, Some(View::Camera(c)) if c.distance_mm == 1800.0));
    assert_eq!(r.notes[1].status, NoteStatus::Resolved);
    assert_eq!(r.notes[1].view, Some(View::Preset(ViewPreset::Top)));
    assert_eq!(
        r.notes[2].anchor,
        Anchor::Node {
            rho_mm: 650.0,
            z_mm: 200.0
        }
    );
    // Saved and read back: the same document.
    let text = r.to_toml_string().unwrap();
    let back = Review::parse(&text, "back.toml", Path::new(".")).unwrap();
    assert_eq!(back, r, "{text}");
}

#[test]
fn a_part_pin_moves_with_its_part() {
    let design = Design::default();
    let r = parse("[[note]]\nid = \"p\"\npart = \"chain3.strut_1\"\nat_mm = [0.0, 0.0, 160.0]\n")
        .unwrap();
    let note = &r.notes[0];
    let mut seen = Vec::new();
    for deg in [
        [95.0, 325.0, 65.0],
        [120.0, 300.0, 40.0],
        [60.0, 340.0, 80.0],
    ] {
        let config = kinematics::forward(&design, MotorAngles(deg.map(f64::to_radians))).unwrap();
        let p = note.world_point(&design, &config);
        // 160 mm up the strut from its link-side joint, along the strut towards A_31.
        let g = config.world();
        let f = frame(&design, &config, Solid::Strut(2, 0));
        assert!((f.origin + 160.0 * f.z - p).norm() < 1e-9);
        // The strut's axis is chain 3's strut direction w_3.
        assert!((f.z - g.w[2].normalize()).norm() < 1e-9);
        seen.push(p);
    }
    assert!((seen[0] - seen[1]).norm() > 10.0 && (seen[1] - seen[2]).norm() > 10.0);
    // A world point stays; a node turns with θ0.
    let r = parse("[[note]]\nid = \"w\"\npoint_mm = [1.0, 2.0, 3.0]\n\n[[note]]\nid = \"q\"\nnode = [600.0, 50.0]\n").unwrap();
    let config = kinematics::forward(
        &design,
        MotorAngles([95f64.to_radians(), 325f64.to_radians(), 65f64.to_radians()]),
    )
    .unwrap();
    assert_eq!(
        r.notes[0].world_point(&design, &config),
        Vec3::new(1.0, 2.0, 3.0)
    );
    let q = r.notes[1].world_point(&design, &config);
    let t = config.pose.theta0;
    assert!((q - Vec3::new(600.0 * t.cos(), 600.0 * t.sin(), 50.0)).norm() < 1e-9);
}

#[test]
fn each_bad_note_is_one_line_naming_its_id_and_field() {
    let cases = [
        (
            "[[note]]\nid = \"a\"\npart = \"chain4.strut_1\"\n",
            "note 'a'.part: 'chain4.strut_1' is no part",
        ),
        (
            "[[note]]\nid = \"b\"\npoint_mm = [1.0, 2.0, 3.0]\nconfiguration = \"nowhere\"\n",
            "note 'b'.configuration: 'nowhere' names no [[configuration]]",
        ),
        (
            "[[note]]\nid = \"c\"\nnode = [600.0, 10.0]\n\n[[note]]\nid = \"c\"\nnode = [600.0, 20.0]\n",
            "note 'c'.id: the id is given twice",
        ),
        (
            "[[note]]\nid = \"d\"\ntext = \"no anchor\"\n",
            "note 'd'.part: no anchor",
        ),
        (
            "[[note]]\nid = \"e\"\npoint_mm = [1.0, 2.0, 3.0]\nnode = [600.0, 10.0]\n",
            "note 'e'.part: two anchors",
        ),
        (
            "[[note]]\nid = \"f\"\npoint_mm = [1.0, nan, 3.0]\n",
            "note 'f'.point_mm",
        ),
        (
            "[[note]]\nid = \"g\"\npart = \"platform\"\nat_mm = [inf, 0.0, 0.0]\n",
            "note 'g'.at_mm",
        ),
        (
            "[[note]]\nid = \"h\"\nnode = [600.0, 10.0]\nstatus = \"done\"\n",
            "note 'h'.status: 'done': expected open or resolved",
        ),
        (
            "[[note]]\nid = \"i\"\nnode = [600.0, 10.0]\ncreated = \"yesterday\"\n",
            "note 'i'.created: 'yesterday': expected an RFC 3339 time",
        ),
        (
            "[[note]]\nid = \"j\"\nat_mm = [0.0, 0.0, 1.0]\npoint_mm = [0.0, 0.0, 1.0]\n",
            "note 'j'.at_mm: a point in a part's frame needs its part",
        ),
        (
            "[[note]]\nid = \"k\"\nnode = [600.0, 10.0]\nview = \"below\"\n",
            "note 'k'.view: 'below'",
        ),
        (
            "[[note]]\nid = \"l\"\nnode = [600.0, 10.0]\ncolour = \"red\"\n",
            "unknown field `colour`",
        ),
        (
            "[[note]]\nid = \"two words\"\nnode = [600.0, 10.0]\n",
            "note.id: \"two words\": an id is letters, digits",
        ),
    ];
    for (text, want) in cases {
        let e = parse(text).unwrap_err();
        assert!(e.contains(want), "{text}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "one line: {e}");
    }
}
