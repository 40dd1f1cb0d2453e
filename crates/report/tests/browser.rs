//! The page in a real browser: headless Chromium opens `index.html` from
//! disk (no server), every figure loads, the console stays free of errors,
//! and the replay canvas draws the robot, plays and switches walks.
//! Screenshots go to the test's temporary folder for a human to look at.
//!
//! Skipped (and says so) where Chromium or chromedriver is not installed;
//! under `CI=true`, it fails there instead.

mod common;

use std::time::Duration;

use common::*;
use serde_json::Value;
use testkit::webdriver;

#[test]
fn the_page_renders_offline_without_console_errors_and_replays_the_walk() {
    let Some((chromium, chromedriver)) = webdriver::installed() else {
        return testkit::missing(
            "chromium not installed (apt-get install -y --no-install-recommends chromium chromium-driver)",
        );
    };
    let dir = scratch!("browser");
    let out = dir.join("report");
    let written = report::write(&full(), &out).unwrap();
    let browser =
        webdriver::Browser::start(&chromium, &chromedriver, &dir.join("profile"), (1280, 1000));
    browser.open(&format!("file://{}", out.join("index.html").display()));
    browser.wait_for("window.gaitlabReplay && document.readyState === 'complete'");

    let images =
        browser.script("return [...document.images].map(i => i.complete && i.naturalWidth > 100);");
    assert_eq!(images.as_array().unwrap().len(), written.figures.len());
    assert!(
        images.as_array().unwrap().iter().all(|ok| ok == &Value::Bool(true)),
        "every figure loads: {images}"
    );
    std::fs::write(dir.join("page-top.png"), browser.screenshot()).unwrap();
    let thesis = browser.script(
        "return [...document.querySelectorAll('#thesis tbody tr')].map(r => r.cells.length);",
    );
    assert_eq!(thesis, serde_json::json!([4, 4, 4]), "the study's table beside the thesis's");

    browser.script("document.getElementById('replay').scrollIntoView();");
    // Saved before the checks, so a failure can be looked at.
    std::fs::write(dir.join("page-replay.png"), browser.screenshot()).unwrap();
    let stats = browser.script("return window.gaitlabReplay.stats();");
    assert_eq!(stats["replays"], 2);
    assert!(stats["drawnFaces"].as_u64().unwrap() > 50, "the robot's faces are drawn: {stats}");
    let robot = robot_box(&stats);
    let (width, height) =
        (stats["canvas"][0].as_f64().unwrap(), stats["canvas"][1].as_f64().unwrap());
    assert!(
        robot[0] >= 0.0 && robot[1] >= 0.0 && robot[2] <= width && robot[3] <= height,
        "robot inside the canvas: {stats}"
    );
    let area = (robot[2] - robot[0]) * (robot[3] - robot[1]);
    assert!(area > 0.02 * width * height, "the robot fills a good part of the view: {stats}");
    // The pixels agree: many distinct colours (shaded faces, floor, shadow).
    let colours = browser.script(
        "const c = document.getElementById('replay-canvas');
         const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
         const seen = new Set();
         for (let i = 0; i < d.length; i += 4) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
         return seen.size;",
    );
    assert!(colours.as_u64().unwrap() > 100, "{colours} colours on the canvas");

    browser.script("document.getElementById('replay-play').click();");
    std::thread::sleep(Duration::from_millis(800));
    let playing = browser.script("return window.gaitlabReplay.stats();");
    assert!(playing["frame"].as_u64().unwrap() > 0, "playing advances the frames: {playing}");
    browser
        .script("document.getElementById('replay-play').click(); window.gaitlabReplay.choose(1);");
    let second = browser
        .script("return [document.getElementById('replay-outcome').textContent, window.gaitlabReplay.stats().frame];");
    assert_eq!(second[1], 0, "a newly chosen walk starts at its beginning");

    let errors: Vec<_> =
        browser.console().into_iter().filter(|(level, _)| level == "SEVERE").collect();
    assert!(errors.is_empty(), "console errors: {errors:?}");
    // The check above can fail: an error the page logs does reach it.
    browser.script("console.error('probe');");
    assert!(
        browser
            .console()
            .iter()
            .any(|(level, message)| level == "SEVERE" && message.contains("probe"))
    );
    eprintln!("screenshots: {}", dir.display());
}

fn robot_box(stats: &Value) -> [f64; 4] {
    std::array::from_fn(|i| stats["robotBox"][i].as_f64().unwrap_or(f64::NAN))
}
