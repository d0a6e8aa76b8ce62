//! The real binary on a machine without graphics drivers (issue 17): the app, `render` and the
//! kiosk exit with status 2 and one paragraph (what was tried, what to install, that the command
//! line still works), never a panic; the command line does work there.
//!
//! "No drivers" is made with the loaders' own variables: the Vulkan loader is pointed at a
//! driver list that does not exist (`VK_ICD_FILENAMES`, `VK_DRIVER_FILES`) and so is GLVND's EGL
//! (`__EGL_VENDOR_LIBRARY_FILENAMES`). No window or display is needed: the adapters are listed
//! before a window is opened, and `DISPLAY` is unset.
#![cfg(feature = "app")]

use std::path::Path;
use std::process::{Command, Output};

fn example() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples/city.json")
}

/// The binary with no graphics driver to be found, its data in `data`.
fn driverless(data: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_foldlings"));
    c.env("FOLDLINGS_DATA_DIR", data)
        .env("VK_ICD_FILENAMES", "/nonexistent/foldlings-test-icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/foldlings-test-icd.json")
        .env("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/foldlings-test-egl.json")
        .env_remove("FOLDLINGS_BACKEND")
        .env_remove("WGPU_BACKEND")
        .env_remove("WGPU_ADAPTER_NAME")
        .env_remove("RUST_BACKTRACE")
        // No X display either: the kiosk cannot show the paragraph on a screen (tests/smoke.sh
        // checks that it does under Xvfb).
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY");
    c
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// Status 2, the paragraph with everything it must say, and no panic.
fn assert_no_gpu_paragraph(o: &Output, what: &str, tried: &[&str]) {
    let t = text(o);
    assert_eq!(o.status.code(), Some(2), "{what}: exit status 2 without graphics: {t}");
    assert!(
        !t.contains("panicked") && !t.contains("backtrace") && !t.contains("RUST_BACKTRACE"),
        "{what}: no panic or backtrace: {t}"
    );
    for want in [
        "no graphics adapter",
        "mesa-vulkan-drivers",
        "libgl1-mesa-dri",
        "foldlings check",
        "foldlings export",
        "foldlings resize",
    ] {
        assert!(t.contains(want), "{what}: the paragraph says {want:?}: {t}");
    }
    for api in tried {
        assert!(t.contains(api), "{what}: it says {api} was tried: {t}");
    }
    assert_eq!(t.trim().lines().count(), 1, "{what}: one paragraph and nothing else: {t}");
}

#[test]
fn the_app_without_drivers_says_what_to_install_and_exits_2() {
    let data = tempfile::tempdir().expect("temp dir");
    let o = driverless(data.path()).arg(example()).output().expect("the binary runs");
    // The automatic choice tries Vulkan, then GL (gpu::AUTO_GL).
    assert_no_gpu_paragraph(&o, "the app (automatic backend)", &["Vulkan (", "OpenGL/GLES (EGL) ("]);
    assert!(!text(&o).contains("kiosk"), "not the kiosk: no word of it: {}", text(&o));
}

#[test]
fn render_and_kiosk_without_drivers_exit_2_and_the_kiosk_says_it_cannot_show_it() {
    let data = tempfile::tempdir().expect("temp dir");
    let png = data.path().join("out.png");
    let o =
        driverless(data.path()).arg("render").arg(example()).arg("--png").arg(&png).output().expect("the binary runs");
    assert_no_gpu_paragraph(&o, "render", &["Vulkan (", "OpenGL/GLES (EGL) ("]);
    assert!(!png.exists(), "no picture was written");
    let o = driverless(data.path())
        .args(["--kiosk", "--export-dir"])
        .arg(data.path().join("kiosk"))
        .output()
        .expect("the binary runs");
    assert_no_gpu_paragraph(&o, "the kiosk", &["Vulkan (", "OpenGL/GLES (EGL) ("]);
    assert!(
        text(&o).contains("The kiosk cannot show this on its screen (no X display: DISPLAY is unset)"),
        "the kiosk says why the screen stays dark: {}",
        text(&o)
    );
}

#[test]
fn a_forced_backend_that_is_not_there_is_the_same_clear_exit() {
    let data = tempfile::tempdir().expect("temp dir");
    // Metal is never built into a Linux or Windows program, Direct3D never into a macOS one.
    let absent = if cfg!(target_vendor = "apple") { "dx12" } else { "metal" };
    let o = driverless(data.path()).env("FOLDLINGS_BACKEND", absent).arg(example()).output().expect("the binary runs");
    let name = if absent == "metal" {
        "Metal (not built into this program)"
    } else {
        "Direct3D 12 (not built into this program)"
    };
    assert_no_gpu_paragraph(&o, &format!("FOLDLINGS_BACKEND={absent}"), &[name]);
    let t = text(&o);
    let tried = t.split("Tried ").nth(1).and_then(|r| r.split(". ").next()).unwrap_or("");
    assert!(
        !tried.is_empty() && !tried.contains("OpenGL") && !tried.contains("Vulkan"),
        "a forced backend is the only one tried ({tried:?}): {t}"
    );
    // With the machine's drivers left alone, an adapter name that no adapter has.
    let mut c = Command::new(env!("CARGO_BIN_EXE_foldlings"));
    let o = c
        .env("FOLDLINGS_DATA_DIR", data.path())
        .env("WGPU_ADAPTER_NAME", "no such graphics card 4711")
        // Mesa's EGL complains on stderr without a runtime folder (root on a bare machine).
        .env("XDG_RUNTIME_DIR", data.path())
        .env_remove("FOLDLINGS_BACKEND")
        .env_remove("WGPU_BACKEND")
        .arg(example())
        .output()
        .expect("the binary runs");
    assert_no_gpu_paragraph(&o, "WGPU_ADAPTER_NAME nonsense", &["Vulkan ("]);
    assert!(
        text(&o).contains("WGPU_ADAPTER_NAME=\"no such graphics card 4711\""),
        "it names the requirement that failed: {}",
        text(&o)
    );
    // A value that is no backend at all: status 2 and the choices.
    let o = driverless(data.path()).env("FOLDLINGS_BACKEND", "glide").arg(example()).output().expect("the binary runs");
    assert_eq!(o.status.code(), Some(2), "an unknown backend is refused with status 2: {}", text(&o));
    assert!(
        text(&o).contains("FOLDLINGS_BACKEND must be vulkan, gl or auto") && !text(&o).contains("panicked"),
        "it says the choices: {}",
        text(&o)
    );
}

#[test]
fn the_command_line_works_without_drivers() {
    let data = tempfile::tempdir().expect("temp dir");
    let o = driverless(data.path()).arg("check").arg(example()).output().expect("the binary runs");
    assert_eq!(o.status.code(), Some(0), "check folds the example without graphics: {}", text(&o));
    let svg = data.path().join("city.svg");
    let o =
        driverless(data.path()).arg("export").arg(example()).arg("--svg").arg(&svg).output().expect("the binary runs");
    assert_eq!(o.status.code(), Some(0), "export works without graphics: {}", text(&o));
    let written = std::fs::read_to_string(&svg).unwrap_or_default();
    assert!(written.contains("<svg") && written.contains("<path"), "the SVG has paths ({} bytes)", written.len());
}
