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

/// The figure with the viewer of `glb`, hidden until [`script`] shows it.
pub(super) fn figure(page: &mut Html, glb: &[u8], caption: &str) {
    html!(
        page,
        "<figure id=\"viewer\" hidden><model-viewer id=\"scene-3d\" camera-controls camera-orbit=\"-35deg 62deg auto\" \
         interaction-prompt=\"none\" shadow-intensity=\"0\" exposure=\"1.1\" \
         environment-image=\"neutral\" alt=\"",
        caption,
        "\" src=\"",
        super::media::data_uri("model/gltf-binary", glb),
        "\"></model-viewer><figcaption>",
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
