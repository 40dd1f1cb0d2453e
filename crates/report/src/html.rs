//! The page: one `index.html` that needs nothing else to be read — the
//! figures are embedded as PNG data, the replay data, script and style are
//! inline — so it works offline and can be mailed alone. The figure files
//! beside it (`figures/*.png|svg`) are for papers.

use std::fmt::Write as _;

use crate::base64;
use crate::data::{Report, Totals};
use crate::figure::Figure;
use crate::style::number;

const STYLE: &str = include_str!("../assets/report.css");
const REPLAY_SCRIPT: &str = include_str!("../assets/replay.js");

/// The rendered figures, by section.
#[derive(Debug, Default)]
pub(crate) struct Figures {
    pub convergence: Vec<Figure>,
    pub pareto: Vec<Figure>,
    pub sensitivity: Vec<Figure>,
    pub correlation: Vec<Figure>,
    pub adaptation: Vec<Figure>,
}

/// Text safe inside HTML elements and attribute values.
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// JSON placed in a `<script>` element: `</` would end the element early.
fn script_safe(json: &str) -> String {
    json.replace("</", "<\\/")
}

pub(crate) fn page(report: &Report, figures: &Figures, replay_json: &str) -> String {
    let title = format!("gaitlab report: {}", report.run.title);
    let mut html = String::new();
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n",
        escape(&title)
    );
    header(&mut html, report, &title);
    summary(&mut html, report);
    section(
        &mut html,
        "convergence",
        "Convergence",
        &figures.convergence,
        "No generation is stored yet.",
    );
    section(&mut html, "fronts", "Pareto fronts", &figures.pareto, &no_front_reason(report));
    section(
        &mut html,
        "sensitivity",
        "Sensitivity",
        &figures.sensitivity,
        "No sensitivity analysis in this store (run `gaitlab sensitivity`).",
    );
    section(
        &mut html,
        "correlation",
        "Correlation",
        &figures.correlation,
        "No correlation analysis in this store (run `gaitlab correlate`).",
    );
    section(
        &mut html,
        "adaptation",
        "Adaptation",
        &figures.adaptation,
        "No adaptation evaluation in this store (run `gaitlab adapt-eval`).",
    );
    identification_table(&mut html, report);
    wilcoxon_table(&mut html, report);
    study_section(&mut html, report);
    replay_section(&mut html, report);
    notes(&mut html, report);
    let _ = writeln!(
        html,
        "<footer>Written by gaitlab {} from {}. Colour maps: viridis and cividis; every value that matters \
         is also printed.</footer>",
        escape(&report.run.program_version),
        escape(&report.run.title)
    );
    if !report.replays.is_empty() {
        let _ = write!(
            html,
            "<script type=\"application/json\" id=\"gaitlab-replays\">{}</script>\n<script>\n{REPLAY_SCRIPT}</script>\n",
            script_safe(replay_json)
        );
    }
    html.push_str("</body>\n</html>\n");
    html
}

fn header(html: &mut String, report: &Report, title: &str) {
    let run = &report.run;
    let totals = &run.totals;
    let _ = write!(html, "<header>\n<h1>{}</h1>\n<dl class=\"facts\">\n", escape(title));
    let mut fact = |name: &str, value: &str| {
        let _ = writeln!(html, "<div><dt>{}</dt><dd>{}</dd></div>", escape(name), escape(value));
    };
    fact("robot", &run.robot);
    fact("controller", &run.controller);
    fact("seed", &run.seed.to_string());
    fact("program", &format!("gaitlab {}", run.program_version));
    fact("config", &run.config_path);
    fact("started", run.started_at.as_deref().unwrap_or("–"));
    fact("finished", run.finished_at.as_deref().unwrap_or("not finished"));
    fact("trials", &trials_text(totals));
    fact("simulated", &duration_text(totals.simulated_s));
    fact("wall time", &duration_text(totals.wall_s));
    fact("trial CPU time", &duration_text(totals.trial_cpu_s));
    html.push_str("</dl>\n");
    if !run.config_text.is_empty() {
        let _ = writeln!(
            html,
            "<details><summary>experiment config ({})</summary><pre>{}</pre></details>",
            escape(&run.config_path),
            escape(&run.config_text)
        );
    }
    html.push_str("<nav>");
    for (id, name) in [
        ("summary", "Contexts"),
        ("convergence", "Convergence"),
        ("fronts", "Pareto fronts"),
        ("sensitivity", "Sensitivity"),
        ("correlation", "Correlation"),
        ("adaptation", "Adaptation"),
        ("thesis", "Beside the thesis"),
        ("replay", "Replay"),
    ] {
        if id != "thesis" || report.study.is_some() {
            let _ = write!(html, "<a href=\"#{id}\">{name}</a>");
        }
    }
    html.push_str("</nav>\n</header>\n");
}

fn trials_text(totals: &Totals) -> String {
    if totals.trials == 0 {
        return "0".into();
    }
    let rate = 100.0 * totals.successes as f64 / totals.trials as f64;
    format!("{} ({} successful, {rate:.0}%)", totals.trials, totals.successes)
}

/// `42 s`, `3.5 min`, `2.1 h`.
pub(crate) fn duration_text(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.1} min", seconds / 60.0)
    } else {
        format!("{:.1} h", seconds / 3600.0)
    }
}

/// Per context: its trials, failures, front and the front's best values.
fn summary(html: &mut String, report: &Report) {
    html.push_str("<section id=\"summary\">\n<h2>Contexts</h2>\n");
    if report.convergence.is_empty() && report.fronts.is_empty() {
        html.push_str("<p class=\"absent\">This store holds no context yet.</p>\n</section>\n");
        return;
    }
    html.push_str(
        "<table>\n<thead><tr><th>context</th><th>generations</th><th>trials</th><th>failed</th><th>front</th>",
    );
    for objective in &report.objectives {
        let better = if objective.maximize { "max" } else { "min" };
        let _ = write!(html, "<th>{} of front, {}</th>", better, escape(&objective.label()));
    }
    html.push_str("</tr></thead>\n<tbody>\n");
    for context in &report.convergence {
        let trials: usize = context.generations.iter().map(|g| g.trials).sum();
        let failures: usize = context.generations.iter().map(|g| g.failures).sum();
        let front = report.fronts.iter().find(|f| f.label == context.label);
        let _ = write!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{trials}</td><td>{failures}</td><td>{}</td>",
            escape(&context.label),
            context.generations.len(),
            front.map_or(0, |f| f.points.len())
        );
        for (k, objective) in report.objectives.iter().enumerate() {
            let values = front
                .into_iter()
                .flat_map(|f| f.points.iter().filter_map(|p| p.get(k).copied().flatten()));
            let best =
                if objective.maximize { values.reduce(f64::max) } else { values.reduce(f64::min) };
            let _ = write!(html, "<td>{}</td>", best.map_or("–".into(), number));
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</tbody>\n</table>\n</section>\n");
}

fn no_front_reason(report: &Report) -> String {
    if report.objectives.len() < 2 {
        "Fronts need at least two objectives.".into()
    } else {
        "No context has a stored front yet (or every front is empty after the front filter).".into()
    }
}

fn section(html: &mut String, id: &str, name: &str, figures: &[Figure], absent: &str) {
    let _ = write!(html, "<section id=\"{id}\">\n<h2>{name}</h2>\n");
    if figures.is_empty() {
        let _ = writeln!(html, "<p class=\"absent\">{}</p>", escape(absent));
    }
    for figure in figures {
        let _ = write!(
            html,
            "<figure id=\"figure-{name_attr}\">\n<img alt=\"{alt}\" src=\"data:image/png;base64,{data}\">\n\
             <figcaption><strong>{alt}.</strong> {caption} <span class=\"files\">(<a href=\"figures/{name_attr}.svg\">SVG</a>, \
             <a href=\"figures/{name_attr}.png\">PNG</a>)</span></figcaption>\n</figure>\n",
            name_attr = escape(&figure.name),
            alt = escape(&figure.title),
            data = base64::encode(&figure.png),
            caption = escape(&figure.caption),
        );
    }
    html.push_str("</section>\n");
}

/// The identification figure's points, as numbers.
fn identification_table(html: &mut String, report: &Report) {
    let Some(adaptation) = &report.adaptation else { return };
    let variables: Vec<_> =
        adaptation.identification.iter().filter(|v| !v.points.is_empty()).collect();
    if variables.is_empty() {
        return;
    }
    html.push_str(
        "<section id=\"identification\">\n<h3>Identified contexts</h3>\n<details><summary>each unknown context and \
         the sampled context identification chose</summary>\n<table>\n<thead><tr><th>variable, dataset</th>\
         <th>real</th><th>identified</th><th>error</th></tr></thead>\n<tbody>\n",
    );
    for variable in variables {
        for &(real, identified) in &variable.points {
            let _ = writeln!(
                html,
                "<tr><td>{}, {}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(&variable.name),
                escape(&variable.dataset),
                number(real),
                number(identified),
                number(identified - real)
            );
        }
    }
    html.push_str("</tbody>\n</table>\n</details>\n</section>\n");
}

fn wilcoxon_table(html: &mut String, report: &Report) {
    let Some(adaptation) = &report.adaptation else { return };
    if adaptation.tests.is_empty() {
        return;
    }
    html.push_str(
        "<section id=\"wilcoxon\">\n<h3>Wilcoxon signed-rank tests</h3>\n<table>\n<thead><tr><th>preset</th>\
         <th>measure</th><th>comparison</th><th>pairs</th><th>p-value</th><th>p &lt; 0.05</th></tr></thead>\n<tbody>\n",
    );
    for test in &adaptation.tests {
        let p = test.p_value.map_or("undefined".to_string(), |p| {
            if p < 1e-3 { format!("{p:.1e}") } else { format!("{p:.3}") }
        });
        let significant = test.p_value.is_some_and(|p| p < 0.05);
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{} vs {}</td><td>{}</td><td>{p}</td><td>{}</td></tr>",
            escape(&test.preset),
            escape(&test.measure),
            escape(&test.first),
            escape(&test.second),
            test.pairs,
            if significant { "yes" } else { "no" }
        );
    }
    html.push_str("</tbody>\n</table>\n</section>\n");
}

/// A study's tables beside the thesis's, when a study made the store.
fn study_section(html: &mut String, report: &Report) {
    let Some(study) = &report.study else { return };
    let _ = write!(
        html,
        "<section id=\"thesis\">\n<h2>Beside the thesis</h2>\n<p>This store is `gaitlab study {} --scale {}`: \
         {}. Each of its tables beside the thesis's published one (data/thesis-tables.toml), as the command \
         prints them.</p>\n",
        escape(&study.name),
        escape(&study.scale),
        escape(&study.about)
    );
    if study.tables.is_empty() {
        html.push_str("<p class=\"absent\">No table of the study is in the store yet.</p>\n");
    }
    for table in &study.tables {
        let _ = write!(
            html,
            "<table id=\"{}\">\n<caption>{}</caption>\n<thead><tr>",
            escape(&table.name),
            escape(&table.title)
        );
        for name in &table.header {
            let _ = write!(html, "<th>{}</th>", escape(name));
        }
        html.push_str("</tr></thead>\n<tbody>\n");
        for row in &table.rows {
            html.push_str("<tr>");
            for cell in row {
                let _ = write!(html, "<td>{}</td>", escape(cell));
            }
            html.push_str("</tr>\n");
        }
        html.push_str("</tbody>\n</table>\n");
    }
    html.push_str("</section>\n");
}

fn replay_section(html: &mut String, report: &Report) {
    html.push_str("<section id=\"replay\">\n<h2>Replay</h2>\n");
    if report.replays.is_empty() {
        html.push_str(
            "<p class=\"absent\">No walk to replay: no front holds a solution.</p>\n</section>\n",
        );
        return;
    }
    html.push_str(
        "<p>The walks re-simulated from the stored parameters. Drag to turn the camera, scroll to zoom, \
         double-click to reset the view.</p>\n<div class=\"replay\">\n<div class=\"controls\">\n\
         <select id=\"replay-select\" aria-label=\"walk\"></select>\n\
         <button id=\"replay-play\" type=\"button\">Play</button>\n\
         <input id=\"replay-scrub\" type=\"range\" min=\"0\" max=\"0\" value=\"0\" aria-label=\"time\">\n\
         <span id=\"replay-clock\">0.00 s</span>\n\
         <label>speed <select id=\"replay-speed\"><option value=\"0.25\">¼×</option><option value=\"0.5\">½×</option>\
         <option value=\"1\" selected>1×</option><option value=\"2\">2×</option></select></label>\n\
         <label><input id=\"replay-follow\" type=\"checkbox\" checked> camera follows the torso</label>\n\
         </div>\n<canvas id=\"replay-canvas\" width=\"960\" height=\"540\"></canvas>\n\
         <p id=\"replay-outcome\"></p>\n</div>\n</section>\n",
    );
}

fn notes(html: &mut String, report: &Report) {
    if report.notes.is_empty() {
        return;
    }
    html.push_str("<section id=\"notes\">\n<h2>Notes</h2>\n<ul class=\"notes\">\n");
    for note in &report.notes {
        let _ = writeln!(html, "<li>{}</li>", escape(note));
    }
    html.push_str("</ul>\n</section>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_and_json_cannot_break_out_of_their_elements() {
        assert_eq!(
            escape("<b>\"a\" & 'b'</b>"),
            "&lt;b&gt;&quot;a&quot; &amp; &#39;b&#39;&lt;/b&gt;"
        );
        assert_eq!(
            script_safe(r#"{"title":"</script><script>"}"#),
            r#"{"title":"<\/script><script>"}"#
        );
    }

    #[test]
    fn a_study_s_tables_are_shown_cell_for_cell_and_only_for_a_study() {
        let plain = Report::default();
        let html = page(&plain, &Figures::default(), "");
        assert!(!html.contains("id=\"thesis\""), "no study, no section");
        let study = crate::data::Study {
            name: "darwin-slopes".into(),
            scale: "tiny".into(),
            about: "DARwIn-OP on ramps".into(),
            tables: vec![crate::data::TextTable {
                name: "study-5.18".into(),
                title: "Thesis Table 5.18 beside gaitlab's <rates>".into(),
                header: vec!["front".into(), "source".into(), "ramp=0".into()],
                rows: vec![
                    vec!["ramp=0".into(), "gaitlab".into(), "80.0".into()],
                    vec!["ramp=0".into(), "thesis".into(), "90.4".into()],
                    vec!["ramp=0".into(), "difference".into(), "-10.4".into()],
                ],
            }],
        };
        let html = page(&Report { study: Some(study), ..plain }, &Figures::default(), "");
        assert!(html.contains("<a href=\"#thesis\">Beside the thesis</a>"));
        assert!(html.contains("`gaitlab study darwin-slopes --scale tiny`: DARwIn-OP on ramps."));
        assert!(html.contains(
            "<table id=\"study-5.18\">\n<caption>Thesis Table 5.18 beside gaitlab&#39;s &lt;rates&gt;</caption>"
        ));
        assert!(html.contains("<tr><td>ramp=0</td><td>difference</td><td>-10.4</td></tr>"));
    }

    #[test]
    fn durations_pick_a_readable_unit() {
        assert_eq!(duration_text(42.4), "42 s");
        assert_eq!(duration_text(210.0), "3.5 min");
        assert_eq!(duration_text(9000.0), "2.5 h");
    }
}
