//! Windowed rendering into a winit window's surface, with the same drawing code as headless.

use std::sync::Arc;

use winit::window::Window;

use crate::config::RenderConfig;
use crate::error::CockpitError;
use crate::gpu::{Core, request_device};
use crate::state::CockpitState;

/// Draws the cockpit into a window. The app owns the winit event loop (on the main thread),
/// creates the window, and calls [`SurfaceRenderer::resize`] on `Resized` and
/// [`SurfaceRenderer::render`] on `RedrawRequested`.
pub struct SurfaceRenderer {
    surface: wgpu::Surface<'static>,
    surface_config: wgpu::SurfaceConfiguration,
    core: Core,
    config: RenderConfig,
    window: Arc<Window>,
}

impl SurfaceRenderer {
    /// Creates a device able to present to `window`. The window's inner size overrides the
    /// configured size.
    pub fn new(window: Arc<Window>, config: &RenderConfig) -> Result<Self, CockpitError> {
        let size = window.inner_size();
        let config = config.with_size(size.width.max(16), size.height.max(16));
        config.validate()?;
        let instance = wgpu::Instance::new(
            wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(window.clone())),
        );
        let surface = match instance.create_surface(window.clone()) {
            Ok(s) => s,
            // wgpu says only "failed to create surface for any enabled backend" when there is no
            // driver at all: ask for any adapter, so that case gets the NoAdapter error (which
            // names the packages to install), as the headless renderer does.
            Err(e) => {
                request_device(&instance, None)?;
                return Err(CockpitError::Surface(e.to_string()));
            }
        };
        let (adapter, device, queue, errors) = request_device(&instance, Some(&surface))?;
        let caps = surface.get_capabilities(&adapter);
        // An sRGB format, so colours match the headless frames; fall back to what there is.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| {
                CockpitError::Surface(format!(
                    "adapter '{}' cannot present to this window",
                    adapter.get_info().name
                ))
            })?;
        let present_mode = if config.vsync {
            wgpu::PresentMode::AutoVsync
        } else {
            wgpu::PresentMode::AutoNoVsync
        };
        let alpha_mode = caps
            .alpha_modes
            .first()
            .copied()
            .unwrap_or(wgpu::CompositeAlphaMode::Auto);
        // Copy destination too where the surface allows it: the cached panel is copied in.
        let usage =
            wgpu::TextureUsages::RENDER_ATTACHMENT | (caps.usages & wgpu::TextureUsages::COPY_DST);
        let surface_config = wgpu::SurfaceConfiguration {
            usage,
            format,
            color_space: Default::default(),
            width: config.width_px,
            height: config.height_px,
            present_mode,
            desired_maximum_frame_latency: 2,
            alpha_mode,
            view_formats: vec![],
        };
        let core = Core::new(adapter, device, queue, errors, format, config.msaa_samples)?;
        surface.configure(&core.device, &surface_config);
        Ok(Self {
            surface,
            surface_config,
            core,
            config,
            window,
        })
    }

    /// Follows a window resize. A zero size (minimised) is remembered and frames are skipped.
    pub fn resize(&mut self, width_px: u32, height_px: u32) {
        let candidate = self.config.with_size(width_px, height_px);
        if width_px == 0 || height_px == 0 || candidate.validate().is_err() {
            self.surface_config.width = 0;
            return;
        }
        self.config = candidate;
        self.surface_config.width = width_px;
        self.surface_config.height = height_px;
        self.surface
            .configure(&self.core.device, &self.surface_config);
    }

    /// The configuration in use (its size follows the window).
    pub fn config(&self) -> &RenderConfig {
        &self.config
    }

    /// The window drawn into.
    pub fn window(&self) -> &Arc<Window> {
        &self.window
    }

    /// Adapter name, backend and device type, for logs and reports.
    pub fn adapter_description(&self) -> String {
        self.core.adapter_description()
    }

    /// Draws and presents one frame. Returns `Ok(false)` when no frame could be presented this
    /// time (minimised, occluded, surface outdated and reconfigured): call again next redraw.
    pub fn render(&mut self, state: &CockpitState) -> Result<bool, CockpitError> {
        if self.surface_config.width == 0 {
            return Ok(false);
        }
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface
                    .configure(&self.core.device, &self.surface_config);
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                let msg = self
                    .core
                    .errors
                    .take()
                    .unwrap_or_else(|| "surface validation error".into());
                return Err(CockpitError::Surface(msg));
            }
        };
        let mut encoder =
            self.core
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("window frame"),
                });
        self.core
            .encode(&mut encoder, &frame.texture, &self.config, state);
        self.core.queue.submit(Some(encoder.finish()));
        self.window.pre_present_notify();
        self.core.queue.present(frame);
        if let Some(msg) = self.core.errors.take() {
            return Err(CockpitError::Gpu(msg));
        }
        Ok(true)
    }
}
