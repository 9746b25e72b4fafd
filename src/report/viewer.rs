//! The report's interactive 3D view: the scene's binary glTF ([`crate::gltf`]) inlined as a
//! `data:model/gltf-binary;base64,…` URI in Google's `<model-viewer>`, vendored from npm
//! (vendor/model-viewer: its version, licence and the script that refreshes it) and inlined
//! too, so the page stays one file with no external resource. The figure is hidden until
//! the script runs: without scripting (and in print) the PNG views stand alone.

use super::html::{Html, html};

/// The vendored viewer, as the npm registry ships it (vendor/model-viewer/refresh.sh checks
/// that it holds no `</script`).
pub const MODEL_VIEWER_JS: &str = include_str!("../../vendor/model-viewer/model-viewer-umd.min.js");

/// Its version (vendor/model-viewer/VERSION).
pub fn model_viewer_version() -> &'static str {
    include_str!("../../vendor/model-viewer/VERSION").trim()
}

/// A note as a hotspot of the viewer: its number, id, text, whether it is open, and where
/// it is pinned in the model's frame (metres, glTF's Y up).
pub(super) struct Hotspot {
    pub number: usize,
    pub id: String,
    pub text: String,
    pub open: bool,
    pub position_m: [f32; 3],
}

impl Hotspot {
    /// The hotspots of a scene's pins: the world's (x, y, z) mm is the model's (x, z, −y) m
    /// (the glTF root turns Z up into Y up).
    pub fn of_pins(pins: &[crate::scene::Pin]) -> Vec<Hotspot> {
        pins.iter()
            .map(|p| Hotspot {
                number: p.number,
                id: p.id.clone(),
                text: p.text.clone(),
                open: p.open,
                position_m: [
                    p.position.x * 1e-3,
                    p.position.z * 1e-3,
                    -p.position.y * 1e-3,
                ],
            })
            .collect()
    }
}

/// The figure with the viewer of `glb` and the notes' hotspots (static elements: their
/// text escaped), hidden until [`script`] shows it.
pub(super) fn figure(page: &mut Html, glb: &[u8], caption: &str, hotspots: &[Hotspot]) {
    html!(
        page,
        "<figure id=\"viewer\" hidden><model-viewer id=\"scene-3d\" camera-controls camera-orbit=\"-35deg 62deg auto\" \
         interaction-prompt=\"none\" shadow-intensity=\"0\" exposure=\"1.1\" \
         environment-image=\"neutral\" alt=\"",
        caption,
        "\" src=\"",
        super::media::data_uri("model/gltf-binary", glb),
        "\">"
    );
    for h in hotspots {
        let [x, y, z] = h.position_m;
        html!(
            page,
            "<button class=\"hotspot ",
            if h.open { "open" } else { "resolved" },
            "\" slot=\"hotspot-",
            h.id,
            "\" data-position=\"",
            format!("{x}m {y}m {z}m"),
            "\" data-normal=\"0m 1m 0m\" data-visibility-attribute=\"visible\"><span class=\"pin\">",
            h.number,
            "</span>",
            h.text,
            "</button>"
        );
    }
    html!(
        page,
        "</model-viewer><figcaption>",
        caption,
        " Drag to orbit, right-drag (or shift-drag, two fingers) to pan, scroll or pinch to \
         zoom. The same scene as <code>fullcircle --headless --gltf</code> writes, in metres.\
         </figcaption></figure>"
    );
}

/// The viewer's script and the line that shows its figure.
pub(super) fn script(page: &mut Html) {
    html!(
        page,
        "<script>",
        Html::vetted(
            "the vendored model-viewer bundle, checked for </script by refresh.sh and a test",
            MODEL_VIEWER_JS.to_string()
        ),
        "</script><script>document.getElementById(\"viewer\").hidden = false;</script>\n"
    );
}
