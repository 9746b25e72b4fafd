//! The report's HTML pieces: the [`Html`] type every page is built of (text is escaped on
//! the way in, by construction), number cells with their exact values, the date, the drawing
//! names of the kinds, and the stylesheet (screen and A4 print).

use std::fmt::Write as _;

/// HTML markup. Only three things become one: markup written in the source (string
/// literals given to [`html!`], or [`Html::markup`] of a `&'static str`), text — every
/// `&str`, `String` or number pushed, escaped on the way in — and the output of a generator
/// that escapes its own text ([`Html::vetted`]: plotters' SVG, base64 `data:` URIs). A
/// user's string cannot become markup by forgetting a call: there is no call to forget.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Html(String);

impl Html {
    pub fn new() -> Self {
        Self(String::new())
    }

    /// Markup written in the source.
    pub fn markup(&mut self, m: &'static str) {
        self.0.push_str(m);
    }

    /// Appends a piece: text escaped, markup as it is.
    pub fn push<R: Render + ?Sized>(&mut self, piece: &R) {
        piece.render(&mut self.0);
    }

    /// The output of a generator that escapes the text it writes (plotters' SVG backend
    /// escapes `<`, `>`, `&`, quotes in its text and attributes) or writes none (a base64
    /// `data:` URI). `what` names the generator for the reader of the code.
    pub(super) fn vetted(what: &'static str, s: String) -> Self {
        let _ = what;
        Self(s)
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }

    pub fn into_string(self) -> String {
        self.0
    }
}

/// What can go into [`Html`]: text (escaped), numbers (as `Display` writes them) and
/// markup.
pub trait Render {
    fn render(&self, out: &mut String);
}

impl Render for Html {
    fn render(&self, out: &mut String) {
        out.push_str(&self.0);
    }
}

impl Render for str {
    fn render(&self, out: &mut String) {
        for c in self.chars() {
            match c {
                '&' => out.push_str("&amp;"),
                '<' => out.push_str("&lt;"),
                '>' => out.push_str("&gt;"),
                '"' => out.push_str("&quot;"),
                c => out.push(c),
            }
        }
    }
}

impl Render for String {
    fn render(&self, out: &mut String) {
        self.as_str().render(out);
    }
}

impl<R: Render + ?Sized> Render for &R {
    fn render(&self, out: &mut String) {
        (**self).render(out);
    }
}

macro_rules! render_display {
    ($($t:ty),*) => {$(
        impl Render for $t {
            fn render(&self, out: &mut String) {
                let _ = write!(out, "{self}");
            }
        }
    )*};
}
render_display!(usize, u32, u64, i32, i64, f32, f64);

/// A number to `digits` decimals (`{:.digits$}`), as text.
#[derive(Debug, Clone, Copy)]
pub struct Fixed(pub f64, pub usize);

impl Render for Fixed {
    fn render(&self, out: &mut String) {
        let _ = write!(out, "{:.*}", self.1, self.0);
    }
}

/// `x` to `d` decimals.
pub fn fx(x: f64, d: usize) -> Fixed {
    Fixed(x, d)
}

/// A number in scientific notation to `digits` decimals (`{:.digits$e}`).
#[derive(Debug, Clone, Copy)]
pub struct Sci(pub f64, pub usize);

impl Render for Sci {
    fn render(&self, out: &mut String) {
        let _ = write!(out, "{:.*e}", self.1, self.0);
    }
}

/// Appends pieces to an [`Html`] (a variable of type `Html` or `&mut Html`): each string
/// literal is markup written here, every other expression goes through [`Render`] (text
/// escaped). `html!(page, "<td>", name, "</td>")`.
macro_rules! html {
    ($out:ident) => {};
    ($out:ident ,) => {};
    ($out:ident , $l:literal $($rest:tt)*) => {
        $out.markup($l);
        $crate::report::html::html!($out $($rest)*);
    };
    ($out:ident , $e:expr $(, $($rest:tt)*)?) => {
        $out.push(&$e);
        $crate::report::html::html!($out $(, $($rest)*)?);
    };
}
pub(crate) use html;

/// A fragment built on its own: `frag!("<b>", x, "</b>")`.
macro_rules! frag {
    ($($rest:tt)*) => {{
        let mut h = $crate::report::html::Html::new();
        $crate::report::html::html!(h, $($rest)*);
        h
    }};
}
pub(crate) use frag;

/// A table cell of a number: shown to `digits` decimals, the exact value in `data-value`.
pub(super) fn num(v: f64, digits: usize) -> Html {
    frag!(
        "<td class=\"n\" data-value=\"",
        Debug(v),
        "\">",
        fx(v, digits),
        "</td>"
    )
}

/// A number as `{:?}` writes it (the shortest text that reads back exactly).
#[derive(Debug, Clone, Copy)]
pub struct Debug(pub f64);

impl Render for Debug {
    fn render(&self, out: &mut String) {
        let _ = write!(out, "{:?}", self.0);
    }
}

/// Today's date (UTC) as YYYY-MM-DD: the date of [`crate::notes::now_rfc3339`].
pub(super) fn today() -> String {
    crate::notes::now_rfc3339()[..10].to_string()
}

/// What a kind is on the drawing (docs/model.md §7.1, §8's realisation on primitives).
pub fn kind_part(k: usize) -> &'static str {
    [
        "struts of chains 1 and 2: length difference within each strut pair",
        "link-side joint pair of chains 1 and 2: joint spacing e",
        "link-side joint-pair axis of chains 1 and 2: radial direction",
        "link-side joint-pair axis of chains 1 and 2: tangential direction",
        "struts of chain 3: length difference within the strut pair",
        "link-side joint pair of chain 3: joint spacing e",
        "link-side joint-pair axis of chain 3: radial direction",
        "link-side joint-pair axis of chain 3: tangential direction",
        "link-side joint-pair axis of chain 3: axial direction",
    ][k]
}

pub(super) const STYLE: &str = r#"
body { font-family: "DejaVu Sans", "Helvetica", "Arial", sans-serif; color: #1e2026;
       max-width: 1000px; margin: 2em auto; padding: 0 1em; line-height: 1.4; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { border-bottom: 2px solid #3c6ec8; padding-bottom: 0.2em; margin-top: 1.8em; }
h3 { margin-bottom: 0.3em; }
p.how { color: #445; font-style: italic; }
table { border-collapse: collapse; margin: 0.6em 0; }
th, td { border: 1px solid #bbc; padding: 0.2em 0.6em; text-align: left; }
td.n { text-align: right; font-family: "DejaVu Sans Mono", monospace; }
tr.inert td { color: #888; }
figure { margin: 1em 0; }
figure img, figure svg { max-width: 100%; height: auto; border: 1px solid #ccd; }
model-viewer { display: block; width: 100%; height: 560px; background: #fff; border: 1px solid #ccd; }
figcaption { font-size: 0.9em; color: #445; }
.hotspot { background: #fff; border: 2px solid #e26014; border-radius: 12px; padding: 1px 8px;
           font-size: 12px; max-width: 240px; text-align: left; cursor: default; }
.hotspot.resolved { border-color: #6e7882; color: #445; }
.hotspot .pin { font-weight: bold; color: #e26014; margin-right: 0.3em; }
.hotspot.resolved .pin { color: #6e7882; }
.note-open { color: #e26014; font-weight: bold; } .note-resolved { color: #6e7882; }
.ok { color: #1e8c3c; } .bad { color: #c82828; }
code { background: #eef; padding: 0 0.2em; }
@media print {
  @page { size: A4; margin: 15mm; }
  body { max-width: none; margin: 0; font-size: 10pt; }
  section, figure, table { break-inside: avoid; page-break-inside: avoid; }
  h2 { break-after: avoid; page-break-after: avoid; }
  #viewer { display: none !important; }
}
"#;

/// A table row's opening and its kind cell: the kind's contract name, marked (and the row
/// greyed) when it is inert.
pub(super) fn kind_row(kind: &str, inert: bool) -> Html {
    if inert {
        frag!(
            "<tr class=\"inert\"><td><code>",
            kind,
            "</code> (inert)</td>"
        )
    } else {
        frag!("<tr><td><code>", kind, "</code></td>")
    }
}
