//! The report folder appears complete or not at all, and never replaces
//! anything but an earlier report.

mod common;

use common::*;

#[test]
fn an_earlier_report_is_replaced_whole() {
    let out = scratch!("replace").join("report");
    report::write(&full(), &out).unwrap();
    std::fs::write(out.join("figures/stale.png"), b"old").unwrap();
    report::write(&study(2, 1, 2, false), &out).unwrap();
    assert!(!out.join("figures/stale.png").exists(), "nothing of the earlier report stays");
    assert!(out.join("figures/pareto-speed-torque.png").exists());
    let siblings: Vec<_> =
        std::fs::read_dir(out.parent().unwrap()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(siblings, ["report"], "no staging folder is left behind");
}

#[test]
fn a_folder_that_is_not_a_report_is_refused_and_untouched() {
    let out = scratch!("foreign").join("thesis");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("chapter1.tex"), b"\\chapter{}").unwrap();
    let error = report::write(&full(), &out).unwrap_err();
    assert!(error.is_usage());
    assert!(error.to_string().contains("is not a gaitlab report"), "{error}");
    assert_eq!(std::fs::read(out.join("chapter1.tex")).unwrap(), b"\\chapter{}");
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), 1);

    let file = scratch!("file").join("report.html");
    std::fs::write(&file, b"x").unwrap();
    assert!(report::write(&full(), &file).unwrap_err().is_usage(), "a file is not a report folder");
}

#[test]
fn an_unwritable_place_is_a_usage_error_that_names_it() {
    let dir = scratch!("unwritable");
    let blocker = dir.join("plain-file");
    std::fs::write(&blocker, b"x").unwrap();
    let out = blocker.join("report");
    let error = report::write(&full(), &out).unwrap_err();
    assert!(error.is_usage(), "{error}");
    assert!(
        error.to_string().contains("cannot write the report into")
            && error.to_string().contains("plain-file"),
        "{error}"
    );
}

#[test]
fn a_failure_while_writing_leaves_no_folder() {
    let out = scratch!("broken").join("report");
    let mut broken = full();
    broken.replays[1].poses.pop();
    let error = report::write(&broken, &out).unwrap_err();
    assert!(!error.is_usage());
    assert!(error.to_string().contains("slope=2"), "{error}");
    assert!(!out.exists());
    assert_eq!(
        std::fs::read_dir(out.parent().unwrap()).unwrap().count(),
        0,
        "the staging folder is removed"
    );
}

#[test]
fn what_a_killed_report_left_is_removed_by_the_next_one() {
    let out = scratch!("leftover").join("report");
    let parent = out.parent().unwrap().to_owned();
    // 4194304 is Linux's largest process id: this process never ran.
    let dead = parent.join(".report.partial-999999999");
    std::fs::create_dir_all(dead.join("figures")).unwrap();
    // A report being written right now by a live process is left alone.
    let mut writer = std::process::Command::new("sleep").arg("30").spawn().unwrap();
    let live = parent.join(format!(".report.partial-{}", writer.id()));
    std::fs::create_dir_all(&live).unwrap();
    report::write(&full(), &out).unwrap();
    let mut siblings: Vec<_> =
        std::fs::read_dir(&parent).unwrap().map(|e| e.unwrap().file_name()).collect();
    siblings.sort();
    writer.kill().unwrap();
    writer.wait().unwrap();
    assert_eq!(siblings, [live.file_name().unwrap(), out.file_name().unwrap()]);
}
