//! The review document in the core (docs/cli.md "Review files"): what is written is what
//! is read (serde both ways), loading apart from validation, the one bookmark rule and the
//! one resolve.

use fullcircle_core::design::{ClearanceTable, Design};
use fullcircle_core::field::FieldKind;
use fullcircle_core::kinematics;
use fullcircle_core::review::{
    BookmarkOutcome, CameraSpec, Compare, DesignSource, Inputs, NamedConfiguration, Overrides,
    Place, Review, ReviewFile, View, ViewPreset, unreachable_bookmarks,
};
use std::path::Path;

fn other_design() -> Design {
    let mut d = Design {
        name: "longer links".into(),
        ..Design::default()
    };
    d.chain12.active_length = 335.0;
    d.clearance = ClearanceTable {
        strut_radius_mm: Some(3.5),
        ..ClearanceTable::default()
    };
    d
}

fn bookmark(name: &str, place: Place) -> NamedConfiguration {
    NamedConfiguration {
        name: name.into(),
        place,
    }
}

/// Writes, reads back (without touching the disk: no file is referred to) and compares.
fn round_trip(r: &Review) -> String {
    let text = r.to_toml_string().unwrap();
    let back = Review::parse(&text, "test", Path::new(".")).unwrap();
    assert_eq!(&back, r, "{text}");
    text
}

#[test]
fn documents_round_trip_through_their_text() {
    let mut sigma = [1.5; 9];
    sigma[3] = 2.25;
    let full = Review {
        name: "inline \"A\" and B".into(),
        design: DesignSource::Inline(other_design()),
        sigma: Some(sigma),
        cp: Some(1.33),
        distribution: {
            let mut d = [None; 9];
            d[2] = Some(fullcircle_core::analysis::distributions::Distribution::Uniform);
            d
        },
        shift: {
            let mut s = [0.0; 9];
            s[8] = -0.5;
            s
        },
        map: Some(FieldKind::parse("share:phi:dg3").unwrap()),
        view: Some(View::Camera(CameraSpec {
            yaw_deg: -33.25,
            pitch_deg: 41.0,
            distance_mm: 2345.5,
            target_mm: [1.0, -2.5, 100.125],
        })),
        configurations: vec![
            bookmark("far corner", Place::Angles([95.0, 325.0, 65.0])),
            bookmark("inner", Place::Pose([300.0, 20.0, 10.0])),
        ],
        current: Some("inner".into()),
        compare: Some(Compare {
            design: DesignSource::Inline(Design::default()),
            ghost: false,
            ratio: true,
        }),
        ..Review::default()
    };
    let text = round_trip(&full);
    assert!(text.contains("[compare.design]"), "{text}");
    assert!(text.contains("[design.clearance]"), "{text}");
    // The embedded default as design B is written inline, and read back as inline.
    let default_b = Review {
        compare: Some(Compare::of(DesignSource::Default)),
        ..Review::default()
    };
    let text = default_b.to_toml_string().unwrap();
    let back = Review::parse(&text, "test", Path::new(".")).unwrap();
    assert_eq!(
        back.compare.unwrap().design,
        DesignSource::Inline(Design::embedded())
    );
    round_trip(&Review::default());
    round_trip(&Review {
        view: Some(View::Preset(ViewPreset::Side)),
        map: Some(FieldKind::parse("source:uB2_t").unwrap()),
        ..Review::default()
    });
}

#[test]
fn loading_is_apart_from_building_and_checking() {
    // A file that names a design file: decoding reads nothing; building without the loaded
    // design says the file was not read; with it, the document holds it.
    let text = "[review]\ndesign = \"v3.toml\"\nmap = \"phi\"\n";
    let file = ReviewFile::from_toml(text, "r.toml").unwrap();
    assert_eq!(
        file.review.as_ref().unwrap().design.as_deref(),
        Some("v3.toml")
    );
    let err = Review::from_file(file.clone(), Inputs::default()).unwrap_err();
    assert_eq!(err.key, "review.design");
    let inputs = Inputs {
        design: Some(other_design()),
        ..Inputs::default()
    };
    let r = Review::from_file(file, inputs).unwrap();
    assert_eq!(r.map, Some(FieldKind::parse("phi").unwrap()));
    assert_eq!(r.design.design(), other_design());
    r.validate().unwrap();
    // Loading reads the file against the review's folder and names the key when it cannot.
    let file = ReviewFile::from_toml(text, "r.toml").unwrap();
    let e = file.load(Path::new("/nonexistent-folder")).unwrap_err();
    assert_eq!(e.key, "review.design");
}

#[test]
fn validation_checks_reachability_of_a_and_b() {
    let mut unreachable = Design::default();
    unreachable.task.rho_min = 5000.0;
    unreachable.task.rho_max = 6000.0;
    let a = Review {
        design: DesignSource::Inline(unreachable.clone()),
        ..Review::default()
    };
    assert_eq!(a.validate().unwrap_err().key, "design");
    let b = Review {
        compare: Some(Compare::of(DesignSource::Inline(unreachable))),
        ..Review::default()
    };
    assert_eq!(b.validate().unwrap_err().key, "compare.design");
    let current = Review {
        current: Some("nowhere".into()),
        ..Review::default()
    };
    assert_eq!(current.validate().unwrap_err().key, "review.current");
}

#[test]
fn the_bookmark_rule_removes_what_a_design_edit_leaves_unreachable() {
    // "far" sits at the outer top edge of the default design's task section; shorter links
    // no longer reach it.
    let d = Design::default();
    let (c, s) = (0.4f64.cos(), 0.4f64.sin());
    let far = [d.task.rho_max * c, d.task.rho_max * s, d.task.z_max];
    let r = Review {
        configurations: vec![
            bookmark("near", Place::Pose([400.0, 0.0, 100.0])),
            bookmark("far", Place::Pose(far)),
        ],
        current: Some("far".into()),
        ..Review::default()
    };
    r.validate().unwrap();
    let mut shorter = Design::default();
    shorter.chain12.active_length = 250.0;
    shorter.chain12.strut_length = 300.0;
    assert_eq!(
        unreachable_bookmarks(&shorter, &r.configurations)
            .iter()
            .map(|(i, _)| *i)
            .collect::<Vec<_>>(),
        vec![1]
    );
    // Reading refuses such a bookmark, naming it ...
    let mut edited = r.clone();
    edited.design = DesignSource::Inline(shorter);
    let e = edited.validate().unwrap_err();
    assert!(e.key.contains("'far'"), "{e}");
    // ... and after an edit the rule removes it (and the current mark on it), so what is
    // saved reopens.
    let outcome = edited.apply_bookmark_rule();
    assert_eq!(
        outcome,
        BookmarkOutcome {
            removed: vec!["far".into()],
            current_cleared: true,
        }
    );
    assert_eq!(edited.configurations.len(), 1);
    edited.validate().unwrap();
    round_trip(&edited);
}

#[test]
fn one_resolve_with_defaults_and_overrides() {
    let d = Design::default();
    let r = Review {
        sigma: Some([2.0; 9]),
        configurations: vec![bookmark("near", Place::Pose([400.0, 0.0, 100.0]))],
        current: Some("near".into()),
        ..Review::default()
    };
    let plain = r.resolve(&Overrides::default()).unwrap();
    assert_eq!(plain.sigma, [2.0; 9]);
    assert_eq!(plain.field, FieldKind::parse("alpha").unwrap());
    assert_eq!(plain.view, View::Preset(ViewPreset::Iso));
    assert!((plain.config.world().p.x - 400.0).abs() < 1e-9);
    // Overrides win; without a tolerance set the certified optimum stands in.
    let other = kinematics::inverse(&d, kinematics::Pose::default_for(&d)).unwrap();
    let o = Overrides {
        config: Some(other),
        map: Some(FieldKind::parse("position").unwrap()),
        view: Some(View::Preset(ViewPreset::Top)),
        ..Overrides::default()
    };
    let over = r.resolve(&o).unwrap();
    assert_eq!(over.config, other);
    assert_eq!(over.field, FieldKind::parse("position").unwrap());
    assert_eq!(over.view, View::Preset(ViewPreset::Top));
    let opt = Review::default().resolve(&Overrides::default()).unwrap();
    assert_eq!(opt.sigma_source, "the certified optimum");
    assert_eq!(
        opt.sigma,
        fullcircle_core::analysis::allocation::optimum::default_sigma(&d).unwrap()
    );
}
