//! The cockpit window: winit's event loop on the main thread, drawing what a [`Session`] shows.
//!
//! winit allows one event loop per process, so the window outlives the flights: a session (plain
//! `wakesim fly`, or a campaign) starts and ends flights from inside the loop ([`Session::pump`])
//! while the window keeps drawing and stays responsive between them.

use anyhow::{Context, Result};
use cockpit::{CockpitState, RenderConfig, SurfaceRenderer};
use std::sync::Arc;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::PhysicalKey;
use winit::window::{Window, WindowId};

/// What the window shows and where its keys go, for a whole sequence of flights.
pub trait Session {
    /// The state to draw now.
    fn current(&mut self) -> CockpitState;
    /// A key went down or up (winit `KeyCode` name).
    fn key(&mut self, code: String, pressed: bool);
    /// Text typed (winit's text of a key press: letters with shift, digits), for the
    /// questionnaire's free-text answers and answer keys between flights.
    fn text(&mut self, _text: &str) {}
    /// The window lost the focus: keys released meanwhile never arrive.
    fn focus_lost(&mut self);
    /// Move the session on; called on every pass of the event loop. `Ok(false)`: it is over.
    fn pump(&mut self) -> Result<bool>;
    /// The window is closing: end the running flight (its recording is completed) and the
    /// session.
    fn close(&mut self);
    /// The window title now (it names the flight and where it records).
    fn title(&self) -> String;
}

struct App<'s, S: Session> {
    size: (u32, u32),
    session: &'s mut S,
    title: String,
    window: Option<Arc<Window>>,
    renderer: Option<SurfaceRenderer>,
    error: Option<anyhow::Error>,
    fps_count: u32,
    fps_since: Instant,
    fps: f64,
}

impl<S: Session> App<'_, S> {
    fn draw(&mut self) -> Result<()> {
        let Some(r) = self.renderer.as_mut() else {
            return Ok(());
        };
        let mut state: CockpitState = self.session.current();
        state.status_text = format!("{} | {:.0} fps", state.status_text, self.fps);
        r.render(&state).context("rendering failed")?;
        self.fps_count += 1;
        let el = self.fps_since.elapsed().as_secs_f64();
        if el >= 1.0 {
            self.fps = self.fps_count as f64 / el;
            self.fps_count = 0;
            self.fps_since = Instant::now();
        }
        Ok(())
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        if self.error.is_none() {
            self.error = Some(e);
        }
        self.session.close();
        event_loop.exit();
    }
}

impl<S: Session> ApplicationHandler for App<'_, S> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let attrs = Window::default_attributes()
            .with_title(self.title.clone())
            .with_inner_size(winit::dpi::PhysicalSize::new(self.size.0, self.size.1));
        let window = match event_loop.create_window(attrs) {
            Ok(w) => Arc::new(w),
            Err(e) => {
                self.fail(
                    event_loop,
                    anyhow::Error::new(e).context("cannot open the cockpit window"),
                );
                return;
            }
        };
        let inner = window.inner_size();
        let cfg = RenderConfig::default().with_size(inner.width.max(64), inner.height.max(64));
        match SurfaceRenderer::new(window.clone(), &cfg) {
            Ok(r) => self.renderer = Some(r),
            Err(e) => {
                self.fail(
                    event_loop,
                    anyhow::Error::new(e).context(
                        "cannot start the cockpit renderer (`wakesim run` flies headless, with no graphics driver)",
                    ),
                );
                return;
            }
        }
        window.request_redraw();
        self.window = Some(window);
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => {
                self.session.close();
                event_loop.exit();
            }
            WindowEvent::Resized(size) => {
                if let Some(r) = self.renderer.as_mut() {
                    r.resize(size.width.max(1), size.height.max(1));
                }
            }
            WindowEvent::KeyboardInput {
                event:
                    KeyEvent {
                        physical_key: PhysicalKey::Code(code),
                        state,
                        repeat,
                        text,
                        ..
                    },
                ..
            } => {
                // Text repeats while a key is held (typing); controls take edges only.
                if state == ElementState::Pressed
                    && let Some(t) = &text
                {
                    self.session.text(t);
                }
                if !repeat {
                    self.session
                        .key(format!("{code:?}"), state == ElementState::Pressed);
                }
            }
            WindowEvent::Focused(false) => self.session.focus_lost(),
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.draw() {
                    self.fail(event_loop, e);
                    return;
                }
                if let Some(w) = &self.window {
                    w.request_redraw();
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        match self.session.pump() {
            Ok(true) => {
                let t = self.session.title();
                if t != self.title {
                    if let Some(w) = &self.window {
                        w.set_title(&t);
                    }
                    self.title = t;
                }
            }
            Ok(false) => event_loop.exit(),
            Err(e) => self.fail(event_loop, e),
        }
    }
}

/// Open the window and run until the session ends or the window closes.
pub fn run_window<S: Session>(size: (u32, u32), session: &mut S) -> Result<()> {
    let event_loop = EventLoop::new().context(
        "cannot open a window: no display? Run headless with `wakesim run`, or set DISPLAY (e.g. under Xvfb)",
    )?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let title = session.title();
    let mut app = App {
        size,
        session,
        title,
        window: None,
        renderer: None,
        error: None,
        fps_count: 0,
        fps_since: Instant::now(),
        fps: 0.0,
    };
    event_loop.run_app(&mut app).context("window event loop")?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
