//! Which graphics backend the app draws with, chosen before Bevy starts (issue 17).
//!
//! # Policy
//!
//! * `FOLDLINGS_BACKEND=vulkan|gl` (or wgpu's own `WGPU_BACKEND`, if ours is unset) forces one
//!   backend; `metal` and `dx12` are accepted for macOS and Windows builds. Unset or `auto`:
//!   the adapters of Vulkan and then of OpenGL/GLES (EGL) are listed, and the first of these wins:
//!   a Vulkan graphics card, a GL graphics card, a Vulkan software renderer (Mesa's lavapipe), a
//!   GL software renderer (Mesa's llvmpipe). So a machine whose only Vulkan driver is the
//!   software one but whose graphics card has a GL driver (older Intel and AMD) draws on the card.
//!   GL is listed only when Vulkan has no graphics card (it costs a GL context).
//! * `WGPU_ADAPTER_NAME` (wgpu's and Bevy's) is a requirement here: only adapters whose name
//!   contains it (ignoring case) count. Bevy alone falls back to any adapter.
//! * No adapter at all: [`NoGpu`], one paragraph for the terminal (what was tried, what to
//!   install, that the command line still works); the program exits with status 2. Nothing here
//!   panics: a backend whose driver panics while it is listed counts as one without adapters.
//!
//! * On GL the app makes the renderer itself ([`with_renderer`], [`GlRender`]): Bevy 0.19 creates
//!   its wgpu instance without a display (`bevy_render::renderer::initialize_renderer`:
//!   `display: None`), so EGL falls back to Mesa's surfaceless platform, whose configurations
//!   cannot draw into a window. An instance on a display of its own does not do either: wgpu 29
//!   refuses a window surface whose display handle is not the instance's
//!   (`CreateSurfaceError::MismatchingDisplayHandle`, wgpu-core `Instance::create_surface`), and
//!   Bevy's window surfaces carry winit's connection. So the GL instance is made on winit's own
//!   display connection: `bevy_winit` keeps it as `DisplayHandleWrapper` from the moment its
//!   event loop exists (`WinitPlugin::build`, before `RenderPlugin`), and [`GlRender`] takes
//!   `RenderPlugin`'s place in the plugin group, makes the device there (as Bevy asks for it: its
//!   `Functionality` priority) and adds `RenderPlugin` with it.
//!
//! Listing the adapters creates a wgpu instance per backend; it takes tens of milliseconds with
//! Mesa (the note in BENCHMARKS.md, *Graphics backends*).

use std::fmt;

/// What the user asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Request {
    Auto,
    Only(Api),
}

/// The graphics APIs the app can ask wgpu for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Api {
    Vulkan,
    Gl,
    Metal,
    Dx12,
}

impl Api {
    pub fn backends(self) -> wgpu::Backends {
        match self {
            Api::Vulkan => wgpu::Backends::VULKAN,
            Api::Gl => wgpu::Backends::GL,
            Api::Metal => wgpu::Backends::METAL,
            Api::Dx12 => wgpu::Backends::DX12,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Api::Vulkan => "Vulkan",
            Api::Gl => "OpenGL/GLES (EGL)",
            Api::Metal => "Metal",
            Api::Dx12 => "Direct3D 12",
        }
    }
}

/// Parse `FOLDLINGS_BACKEND` (`None`: unset).
pub fn parse_request(s: Option<&str>) -> Result<Request, String> {
    let Some(s) = s.map(str::trim).filter(|s| !s.is_empty()) else { return Ok(Request::Auto) };
    match s.to_ascii_lowercase().as_str() {
        "auto" => Ok(Request::Auto),
        "vulkan" | "vk" => Ok(Request::Only(Api::Vulkan)),
        "gl" | "gles" | "opengl" => Ok(Request::Only(Api::Gl)),
        "metal" => Ok(Request::Only(Api::Metal)),
        "dx12" | "d3d12" => Ok(Request::Only(Api::Dx12)),
        _ => Err(format!("FOLDLINGS_BACKEND must be vulkan, gl or auto (metal, dx12 on macOS, Windows), got {s:?}")),
    }
}

/// The request from the environment: `FOLDLINGS_BACKEND`, else `WGPU_BACKEND`.
pub fn request_from_env() -> Result<Request, String> {
    if let Ok(s) = std::env::var("FOLDLINGS_BACKEND") {
        return parse_request(Some(&s));
    }
    match std::env::var("WGPU_BACKEND") {
        // wgpu's variable may list several ("vulkan,gl"): then our own order decides.
        Ok(s) if !s.contains(',') => {
            parse_request(Some(&s)).map_err(|e| e.replacen("FOLDLINGS_BACKEND", "WGPU_BACKEND", 1))
        }
        _ => Ok(Request::Auto),
    }
}

/// One adapter a backend offers.
#[derive(Clone, Debug, PartialEq)]
pub struct Found {
    pub api: Api,
    pub name: String,
    pub driver: String,
    /// Drawn on the CPU (Mesa's llvmpipe or lavapipe, SwiftShader).
    pub software: bool,
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} on {}", self.api.name(), self.name)?;
        if !self.driver.is_empty() {
            write!(f, " ({})", self.driver)?;
        }
        if self.software {
            write!(f, ", a software renderer")?;
        }
        Ok(())
    }
}

/// What listing one backend's adapters gave: adapters, or why there are none.
pub type Listing = Result<Vec<Found>, String>;

/// No adapter could be had: what was tried and why each gave none.
#[derive(Clone, Debug, PartialEq)]
pub struct NoGpu {
    pub tried: Vec<(Api, String)>,
    /// The `WGPU_ADAPTER_NAME` every adapter had to match.
    pub name: Option<String>,
    /// Whether this is the kiosk, and whether it shows the paragraph on its screen.
    pub kiosk: KioskScreen,
}

/// The kiosk's screen when there is no adapter (plain_screen.rs).
#[derive(Clone, Debug, PartialEq, Default)]
pub enum KioskScreen {
    /// Not the kiosk.
    #[default]
    No,
    /// The kiosk shows the paragraph on its screen too.
    Shown,
    /// The kiosk cannot show it there, and why.
    Dark(String),
}

impl fmt::Display for NoGpu {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let tried: Vec<String> = self.tried.iter().map(|(api, why)| format!("{} ({why})", api.name())).collect();
        write!(f, "foldlings: the app cannot start: no graphics adapter could be opened. Tried {}.", tried.join("; "))?;
        if let Some(n) = &self.name {
            write!(f, " Only adapters named like WGPU_ADAPTER_NAME={n:?} were accepted; unset it to take any.")?;
        }
        write!(
            f,
            " Foldlings needs Vulkan or OpenGL (GLES 3) drivers; Mesa's work on any machine, without a graphics card too \
             (on Debian or Ubuntu: sudo apt install mesa-vulkan-drivers libgl1-mesa-dri libegl1). \
             FOLDLINGS_BACKEND=vulkan or FOLDLINGS_BACKEND=gl forces one backend. \
             The command line works without graphics: foldlings check, foldlings export and foldlings resize (foldlings --help)."
        )?;
        match &self.kiosk {
            KioskScreen::No => {}
            KioskScreen::Shown => write!(f, " The kiosk shows this on its screen too, until a key is pressed there.")?,
            KioskScreen::Dark(why) => write!(f, " The kiosk cannot show this on its screen ({why}).")?,
        }
        Ok(())
    }
}

fn rank(f: &Found) -> u8 {
    match (f.software, f.api) {
        (false, Api::Vulkan | Api::Metal | Api::Dx12) => 0,
        (false, Api::Gl) => 1,
        (true, Api::Vulkan | Api::Metal | Api::Dx12) => 2,
        (true, Api::Gl) => 3,
    }
}

/// Choose among listings (the order of the module documentation), keeping only adapters whose
/// name contains `name` (ignoring case). Pure: the tests feed it made-up listings.
pub fn choose(listings: &[(Api, Listing)], name: Option<&str>) -> Result<Found, NoGpu> {
    let wanted = name.map(str::to_lowercase);
    let mut best: Option<&Found> = None;
    let mut tried = Vec::new();
    for (api, listing) in listings {
        match listing {
            Err(why) => tried.push((*api, why.clone())),
            Ok(found) => {
                let ok: Vec<&Found> = found
                    .iter()
                    .filter(|f| wanted.as_ref().is_none_or(|w| f.name.to_lowercase().contains(w.as_str())))
                    .collect();
                if ok.is_empty() {
                    let why = if found.is_empty() {
                        "no adapter".to_string()
                    } else {
                        let names: Vec<&str> = found.iter().map(|f| f.name.as_str()).collect();
                        format!("only {}", names.join(", "))
                    };
                    tried.push((*api, why));
                }
                for f in ok {
                    if best.is_none_or(|b| rank(f) < rank(b)) {
                        best = Some(f);
                    }
                }
            }
        }
    }
    best.cloned().ok_or(NoGpu { tried, name: name.map(str::to_string), kiosk: KioskScreen::No })
}

/// Whether `listings` already hold the best possible kind of adapter (a graphics card on
/// Vulkan), so GL need not be listed.
fn settled(listings: &[(Api, Listing)]) -> bool {
    listings.iter().any(|(_, l)| l.as_ref().is_ok_and(|v| v.iter().any(|f| rank(f) == 0)))
}

/// List the adapters of one backend (no window needed). A driver that panics while listed
/// counts as none, and its message is kept; the panic prints nothing.
pub fn list(api: Api) -> Listing {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let got = std::panic::catch_unwind(|| list_unguarded(api));
    std::panic::set_hook(hook);
    match got {
        Ok(l) => l,
        Err(p) => {
            let msg = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(format!("the driver failed while listing adapters: {msg}"))
        }
    }
}

fn list_unguarded(api: Api) -> Listing {
    let backends = api.backends();
    if !wgpu::Instance::enabled_backend_features().contains(backends) {
        return Err("not built into this program".into());
    }
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle().with_env();
    desc.backends = backends;
    let instance = wgpu::Instance::new(desc);
    let adapters = bevy::tasks::block_on(instance.enumerate_adapters(backends));
    Ok(adapters
        .iter()
        .map(|a| {
            let i = a.get_info();
            Found {
                api,
                name: i.name.clone(),
                driver: i.driver.clone(),
                software: i.device_type == wgpu::DeviceType::Cpu,
            }
        })
        .collect())
}

/// Whether the automatic choice falls back to GL (when Vulkan has no graphics card). It was off
/// while GL could not present on X11 (module documentation); [`GlRender`] makes it draw there.
const AUTO_GL: bool = true;

/// The backend to start Bevy with, from the environment and the adapters this machine has.
/// `Err(Ok(..))`: no adapter; `Err(Err(..))`: a bad `FOLDLINGS_BACKEND`.
pub fn select() -> Result<Found, Result<NoGpu, String>> {
    let request = request_from_env().map_err(Err)?;
    let name = std::env::var("WGPU_ADAPTER_NAME").ok().filter(|s| !s.is_empty());
    let mut listings = Vec::new();
    match request {
        Request::Only(api) => listings.push((api, list(api))),
        Request::Auto => {
            listings.push((Api::Vulkan, list(Api::Vulkan)));
            if AUTO_GL && !settled(&listings) {
                listings.push((Api::Gl, list(Api::Gl)));
            }
        }
    }
    choose(&listings, name.as_deref()).map_err(Ok)
}

/// `plugins` (Bevy's `DefaultPlugins`, set up) with the renderer for the chosen adapter: on Vulkan
/// (and Metal, Direct3D) Bevy's own `RenderPlugin` made from `settings` limited to that backend; on
/// GL a [`GlRender`] in its place (module documentation).
pub fn with_renderer(
    plugins: bevy::app::PluginGroupBuilder,
    chosen: &Found,
    mut settings: bevy::render::settings::WgpuSettings,
) -> bevy::app::PluginGroupBuilder {
    use bevy::render::RenderPlugin;
    settings.backends = Some(chosen.api.backends());
    if chosen.api != Api::Gl {
        return plugins.set(RenderPlugin { render_creation: settings.into(), ..Default::default() });
    }
    plugins.disable::<RenderPlugin>().add_after::<RenderPlugin>(GlRender { chosen: chosen.clone(), settings })
}

/// Bevy's `RenderPlugin` on GL, made on winit's display connection once `WinitPlugin` has made
/// its event loop (module documentation). Without winit (no `DisplayHandleWrapper`) Bevy makes
/// it as usual. The adapter listed before but not found on that display: the paragraph of
/// [`NoGpu`] and exit status 2, as for no adapter at all.
pub struct GlRender {
    pub chosen: Found,
    pub settings: bevy::render::settings::WgpuSettings,
}

impl bevy::app::Plugin for GlRender {
    fn build(&self, app: &mut bevy::app::App) {
        let display = app.world().get_resource::<bevy::winit::DisplayHandleWrapper>().map(|d| d.0.clone());
        let render_creation = match display {
            None => self.settings.clone().into(),
            Some(display) => {
                gl_render_creation(&self.chosen, &self.settings, Box::new(display)).unwrap_or_else(|none| {
                    eprintln!("{none}");
                    std::process::exit(2)
                })
            }
        };
        app.add_plugins(bevy::render::RenderPlugin { render_creation, ..Default::default() });
    }
}

/// Storage textures a shader stage may use on GL (see [`gl_render_creation`]).
const GL_STORAGE_TEXTURES: u32 = 4;

/// The GL renderer on `display` (winit's): instance, the adapter chosen from the listing (by
/// name; else the display's first), device and queue, as Bevy would ask for them.
fn gl_render_creation(
    chosen: &Found,
    settings: &bevy::render::settings::WgpuSettings,
    display: Box<dyn wgpu::wgt::WgpuHasDisplayHandle>,
) -> Result<bevy::render::settings::RenderCreation, NoGpu> {
    let fail = |why: String| NoGpu { tried: vec![(Api::Gl, why)], name: None, kiosk: KioskScreen::No };
    let mut desc = wgpu::InstanceDescriptor::new_with_display_handle(display);
    desc.backends = wgpu::Backends::GL;
    desc.flags = settings.instance_flags;
    desc.memory_budget_thresholds = settings.instance_memory_budget_thresholds;
    desc.backend_options.gl.gles_minor_version = settings.gles3_minor_version;
    let instance = wgpu::Instance::new(desc);
    let adapters = bevy::tasks::block_on(instance.enumerate_adapters(wgpu::Backends::GL));
    let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
    let Some(adapter) = adapters
        .iter()
        .position(|a| a.get_info().name == chosen.name)
        .or((!adapters.is_empty()).then_some(0))
        .map(|i| adapters[i].clone())
    else {
        return Err(fail(format!("{} was listed, but the window's display has no GL adapter", chosen.name)));
    };
    let info = adapter.get_info();
    // As bevy_render's initialize_renderer with its default priority (Functionality).
    let mut features = adapter.features();
    if info.device_type == wgpu::DeviceType::DiscreteGpu {
        features.remove(wgpu::Features::MAPPABLE_PRIMARY_BUFFERS);
    }
    if let Some(off) = settings.disabled_features {
        features.remove(off);
    }
    features |= settings.features;
    let mut limits = adapter.limits();
    if let Some(c) = settings.constrained_limits.as_ref() {
        limits = limits.or_worse_values_from(c);
    }
    // Bevy's SSAO makes its compute pipelines at start on any device with 5 storage textures a
    // stage, and naga 29 writes its depth gather (`preprocess_depth.wgsl`: textureGather with an
    // offset on a depth texture) as GLSL that Mesa refuses (`textureGatherOffset(sampler2DShadow,
    // vec2, ivec2, int)`); Bevy 0.19 quits on that error. The app has no SSAO: with 4 the plugin
    // leaves itself out (its own check).
    limits.max_storage_textures_per_shader_stage =
        limits.max_storage_textures_per_shader_stage.min(GL_STORAGE_TEXTURES);
    #[allow(unsafe_code, reason = "wgpu's experimental features are enabled only through an unsafe call")]
    let device_desc = wgpu::DeviceDescriptor {
        label: settings.device_label.as_deref(),
        required_features: features,
        required_limits: limits,
        // SAFETY: as Bevy's own renderer asks (bevy_render's initialize_renderer).
        experimental_features: unsafe { wgpu::ExperimentalFeatures::enabled() },
        memory_hints: settings.memory_hints.clone(),
        trace: wgpu::Trace::Off,
    };
    let (device, queue) = bevy::tasks::block_on(adapter.request_device(&device_desc))
        .map_err(|e| fail(format!("{} (of {}) gave no device: {e}", info.name, names.join(", "))))?;
    use bevy::render::renderer::{
        RenderAdapter, RenderAdapterInfo, RenderDevice, RenderInstance, RenderQueue, WgpuWrapper,
    };
    use std::sync::Arc;
    Ok(bevy::render::settings::RenderCreation::manual(
        RenderDevice::from(device),
        RenderQueue(Arc::new(WgpuWrapper::new(queue))),
        RenderAdapterInfo(WgpuWrapper::new(info)),
        RenderAdapter(Arc::new(WgpuWrapper::new(adapter))),
        RenderInstance(Arc::new(WgpuWrapper::new(instance))),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn found(api: Api, name: &str, software: bool) -> Found {
        Found { api, name: name.into(), driver: String::new(), software }
    }

    #[test]
    fn gl_takes_the_render_plugins_place_and_vulkan_keeps_bevys() {
        use bevy::app::PluginGroup;
        use bevy::render::RenderPlugin;
        let vk = with_renderer(bevy::DefaultPlugins.build(), &found(Api::Vulkan, "llvmpipe", true), Default::default());
        assert!(vk.enabled::<RenderPlugin>() && !vk.contains::<GlRender>(), "Vulkan: Bevy's RenderPlugin makes it");
        let gl = with_renderer(bevy::DefaultPlugins.build(), &found(Api::Gl, "llvmpipe", true), Default::default());
        assert!(
            !gl.enabled::<RenderPlugin>() && gl.enabled::<GlRender>(),
            "GL: GlRender in RenderPlugin's place (it adds RenderPlugin on winit's display)"
        );
    }

    #[test]
    fn requests_parse_and_bad_ones_are_named() {
        assert_eq!(parse_request(None), Ok(Request::Auto), "unset is automatic");
        assert_eq!(parse_request(Some(" ")), Ok(Request::Auto), "empty is automatic");
        assert_eq!(parse_request(Some("GL")), Ok(Request::Only(Api::Gl)), "case is ignored");
        assert_eq!(parse_request(Some("vulkan")), Ok(Request::Only(Api::Vulkan)), "vulkan");
        let e = parse_request(Some("glide")).expect_err("an unknown backend is refused");
        assert!(
            e.contains("\"glide\"") && e.contains("vulkan, gl"),
            "the message names the value and the choices: {e}"
        );
    }

    #[test]
    fn a_graphics_card_beats_a_software_renderer_whatever_its_api() {
        let lists = [
            (Api::Vulkan, Ok(vec![found(Api::Vulkan, "llvmpipe (LLVM 15)", true)])),
            (Api::Gl, Ok(vec![found(Api::Gl, "Mesa Intel(R) HD Graphics 4000", false)])),
        ];
        let f = choose(&lists, None).expect("an adapter");
        assert_eq!((f.api, f.software), (Api::Gl, false), "the GL card wins over lavapipe: {f}");
        let lists = [
            (Api::Vulkan, Ok(vec![found(Api::Vulkan, "llvmpipe", true)])),
            (Api::Gl, Ok(vec![found(Api::Gl, "llvmpipe", true)])),
        ];
        assert_eq!(
            choose(&lists, None).expect("an adapter").api,
            Api::Vulkan,
            "between software renderers Vulkan wins"
        );
        let lists =
            [(Api::Vulkan, Err("no Vulkan loader".to_string())), (Api::Gl, Ok(vec![found(Api::Gl, "llvmpipe", true)]))];
        assert_eq!(choose(&lists, None).expect("GL when Vulkan has nothing").api, Api::Gl, "GL is the fallback");
        assert!(
            settled(&[(Api::Vulkan, Ok(vec![found(Api::Vulkan, "AMD", false)]))]),
            "a Vulkan card needs no GL listing"
        );
        assert!(
            !settled(&[(Api::Vulkan, Ok(vec![found(Api::Vulkan, "llvmpipe", true)]))]),
            "lavapipe alone: GL is listed too"
        );
    }

    #[test]
    fn no_adapter_says_what_was_tried_what_to_install_and_what_still_works() {
        let lists = [(Api::Vulkan, Err("no Vulkan driver".to_string())), (Api::Gl, Ok(vec![]))];
        let mut e = choose(&lists, None).expect_err("nothing to draw with");
        let s = e.to_string();
        for want in [
            "Vulkan (no Vulkan driver)",
            "OpenGL/GLES (EGL) (no adapter)",
            "mesa-vulkan-drivers",
            "libgl1-mesa-dri",
            "foldlings check",
            "foldlings export",
            "foldlings resize",
        ] {
            assert!(s.contains(want), "the paragraph says {want:?}: {s}");
        }
        assert!(!s.contains('\n'), "one paragraph, one line: {s}");
        assert!(!s.contains("kiosk"), "not the kiosk: no word of it: {s}");
        e.kiosk = KioskScreen::Shown;
        assert!(e.to_string().contains("The kiosk shows this on its screen too"), "the kiosk's screen shows it: {e}");
        e.kiosk = KioskScreen::Dark("no X display: DISPLAY is unset".into());
        assert!(
            e.to_string().contains("The kiosk cannot show this on its screen (no X display: DISPLAY is unset)."),
            "why the kiosk's screen is dark: {e}"
        );
    }

    #[test]
    fn the_adapter_name_is_a_requirement() {
        let lists = [(Api::Vulkan, Ok(vec![found(Api::Vulkan, "llvmpipe (LLVM 15)", true)]))];
        assert_eq!(
            choose(&lists, Some("LLVMPIPE")).expect("a match ignoring case").name,
            "llvmpipe (LLVM 15)",
            "the name matches"
        );
        let e = choose(&lists, Some("no such gpu")).expect_err("no adapter of that name");
        let s = e.to_string();
        assert!(
            s.contains("only llvmpipe (LLVM 15)") && s.contains("WGPU_ADAPTER_NAME=\"no such gpu\""),
            "it says what there was and why it was refused: {s}"
        );
    }

    #[test]
    fn a_backend_not_built_in_has_no_adapters_and_does_not_panic() {
        // Metal is compiled only on Apple systems, Direct3D only on Windows.
        let api = if cfg!(target_vendor = "apple") { Api::Dx12 } else { Api::Metal };
        let got = list(api);
        assert!(
            got.as_ref().is_err_and(|e| e.contains("not built")) || got.as_ref().is_ok_and(|v| v.is_empty()),
            "{api:?} on this system: {got:?}"
        );
    }
}
