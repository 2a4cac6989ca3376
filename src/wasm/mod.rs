//! JavaScript bindings (wasm32 only). The only place that knows wasm-bindgen and js-sys.
#![cfg(target_arch = "wasm32")]
