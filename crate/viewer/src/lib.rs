//! # physcam-viewer
//!
//! The web viewer: an eframe app that renders a glTF scene with wgpu (WebGPU, WebGL2 fallback),
//! moves the camera with `physcam-dynamics` under the summed forces of keyboard, mouse, touch,
//! gamepad and 3D mouse, and tunes every parameter live in an egui panel.
//!
//! The browser-free logic is `physcam_core::Session`; [`app`] draws it, [`panel`]'s sections edit
//! it, and [`web`] maps the page onto it.

pub mod app;
pub mod bridge;
mod dock;
mod geometry;
mod input;
mod lesson_bar;
mod materials;
mod mount;
mod overlay;
pub mod panel;
pub mod platform;
mod prebuilt;
pub mod render;
mod scenes;
mod screen;
mod stats;
mod style;
mod upload;
mod views;
#[cfg(target_arch = "wasm32")]
pub mod web;
