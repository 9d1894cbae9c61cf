//! `report.html` of `strato paper`: the printed tables and every figure on one page, each figure
//! with the paragraph that says what it shows (when there is one).

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The report page; figures are the SVG files beside it, `notes` are (file, lines): lines that
/// start with "- " become a list.
pub fn html(text: &str, figures: &[(String, String)], notes: &[(String, Vec<String>)]) -> String {
    let mut s = String::from(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Strato: paper scenario</title>\n\
         <link rel=\"icon\" href=\"data:,\">\n<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;}\
         pre{background:#f4f4f4;padding:1em;overflow-x:auto;white-space:pre}figure{margin:2em 0}img{width:100%}</style>\n\
         </head><body>\n<h1>Strato: observer-based BNFTSMC on the paper's scenario</h1>\n\
         <p>Produced by <code>strato paper</code>. Airship parameters are assumed (docs/model.md): the paper's \
         Table 2 digits are not expected, only their orders of magnitude. Table 2 is the paper's continuous \
         analysis; \"As deployed\" runs the same laws as a digital controller (sampled measurement), with the \
         paper's ESO and with the discrete observer of docs/control.md.</p>\n<pre>",
    );
    s += &escape(text);
    s += "</pre>\n";
    // The figures with a note (the as-deployed one) first: they are what the text discusses.
    let noted = |f: &str| notes.iter().find(|(n, _)| n == f).map(|(_, p)| p);
    let mut ordered: Vec<&(String, String)> = figures.iter().filter(|(f, _)| noted(f).is_some()).collect();
    ordered.extend(figures.iter().filter(|(f, _)| noted(f).is_none()));
    for (file, caption) in ordered {
        s += &format!(
            "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
            escape(file),
            escape(caption),
            escape(caption)
        );
        if let Some(lines) = noted(file) {
            let mut in_list = false;
            for l in lines {
                match l.strip_prefix("- ") {
                    Some(item) => {
                        if !in_list {
                            s += "<ul>\n";
                            in_list = true;
                        }
                        s += &format!("<li>{}</li>\n", escape(item));
                    }
                    None => {
                        if in_list {
                            s += "</ul>\n";
                            in_list = false;
                        }
                        s += &format!("<p>{}</p>\n", escape(l));
                    }
                }
            }
            if in_list {
                s += "</ul>\n";
            }
        }
    }
    s += "</body></html>\n";
    s
}
