//! Ctrl-C (SIGINT) during a trace: the records computed so far are on disk and the exit code is
//! 130 (128 + SIGINT), as for any interrupted Unix tool.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn sigint_during_a_trace_keeps_the_written_records() {
    let dir = std::env::temp_dir().join(format!("softbeam-interrupt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("long.toml");
    // A slow path: a fine mesh and a long post-buckling branch.
    std::fs::write(
        &scene,
        r#"
[beam]
law = "timoshenko"
slenderness = 10.0
[supports]
left = "pinned"
right = "sliding"
[[load]]
kind = "end-force"
at = "right"
direction = [-1.0, 0.0]
[analysis]
kind = "post-buckling"
mode = 1
max_end_rotation = 3.0
max_points = 100000
[resolution]
elements = 4000
order = 2
"#,
    )
    .unwrap();
    let out = dir.join("long.csv");
    let child = Command::new(env!("CARGO_BIN_EXE_softbeam"))
        .args(["trace", scene.to_str().unwrap(), "--format", "csv", "--out"])
        .arg(&out)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the header and a first record, then interrupt.
    let t0 = Instant::now();
    loop {
        let lines = std::fs::read_to_string(&out)
            .map(|s| s.lines().count())
            .unwrap_or(0);
        if lines >= 2 || t0.elapsed() > Duration::from_secs(120) {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let res = child.wait_with_output().unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(
        res.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    assert!(String::from_utf8_lossy(&res.stderr).contains("interrupted"));
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("step,load,"));
    assert!(lines.count() >= 1);
}
