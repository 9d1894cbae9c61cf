//! `report.html` of `strato paper`: the printed tables and every figure on one page.

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The report page; figures are the SVG files beside it.
pub fn html(text: &str, figures: &[(String, String)]) -> String {
    let mut s = String::from(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Strato: paper scenario</title>\n\
         <link rel=\"icon\" href=\"data:,\">\n<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;}\
         pre{background:#f4f4f4;padding:1em;overflow-x:auto;white-space:pre-wrap}figure{margin:2em 0}img{width:100%}</style>\n\
         </head><body>\n<h1>Strato: observer-based BNFTSMC on the paper's scenario</h1>\n\
         <p>Produced by <code>strato paper</code>. Airship parameters are assumed (shared/spec/model.md): the paper's \
         Table 2 digits are not expected, only their orders of magnitude.</p>\n<pre>",
    );
    s += &escape(text);
    s += "</pre>\n";
    for (file, caption) in figures {
        s += &format!("<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n", escape(file), escape(caption), escape(caption));
    }
    s += "</body></html>\n";
    s
}
