// The entry point of the aloft npm package: the wasm-bindgen bindings in ./aloft.js, with
// every method of every class guarded against use after free().
//
// A freed object's handle is 0; calling into wasm with it would throw from inside a wasm
// frame, which skips Rust's epilogues and, after enough such calls, corrupts the module for
// every object. The guard refuses the call in JavaScript, before wasm is entered, and says
// what happened. Everything else (argument checks, errors) is the Rust side's.
"use strict";

const aloft = require("./aloft.js");

/** Wrap every method and getter of `cls` (a wasm-bindgen class) with a liveness check. */
function guard(cls) {
  const proto = cls.prototype;
  for (const key of Reflect.ownKeys(proto)) {
    if (key === "constructor" || key === "free" || key === "__destroy_into_raw" || key === Symbol.dispose) continue;
    const d = Object.getOwnPropertyDescriptor(proto, key);
    const what = `${cls.name}.${String(key)}`;
    const live = (self) => {
      if (!(self instanceof cls)) throw new TypeError(`${what}: called on something that is not a ${cls.name}`);
      if (self.__wbg_ptr === 0) {
        throw new Error(`${what}: this ${cls.name} has been freed (by free() or at the end of its using block); create a new one`);
      }
    };
    if (typeof d.value === "function") {
      const f = d.value;
      d.value = { [key](...args) { live(this); return f.apply(this, args); } }[key];
    }
    if (typeof d.get === "function") {
      const g = d.get;
      d.get = function () { live(this); return g.call(this); };
    }
    if (typeof d.set === "function") {
      const s = d.set;
      d.set = function (v) { live(this); s.call(this, v); };
    }
    Object.defineProperty(proto, key, d);
  }
  // free() twice is harmless: the second does nothing. The bindings make Symbol.dispose
  // (a using block's end) the unguarded free, so it becomes this one too: disposing of a
  // freed object would otherwise enter wasm with the handle 0.
  const free = proto.free;
  proto.free = function () { if (this instanceof cls && this.__wbg_ptr !== 0) free.call(this); };
  if (typeof Symbol.dispose === "symbol" && Symbol.dispose in proto) proto[Symbol.dispose] = proto.free;
}

// Simulation.observe(out) without most of the boundary's fixed cost, which for a vehicle
// without aerodynamics is about half of what observe() costs: wasm writes the observation
// into the simulation's own buffer and returns its address, and JavaScript copies it into
// `out` through a view of that buffer kept for the object in a WeakMap (never handed out;
// made again when wasm memory grows or setObservation changes the layout). Anything but a
// Float64Array long enough takes the checked path, which throws the error the Rust side
// words. Installed
// before the guard, so observe() is guarded like every method; the unguarded functions it
// calls are only ever called on a live object.
{
  const proto = aloft.Simulation.prototype;
  const checked = proto.observe;
  const inPlace = proto.__observeInPlace;
  const names = proto.observationNames;
  const setLayout = proto.setObservation;
  const memory = aloft.__memory();
  const views = new WeakMap();
  proto.observe = function observe(out) {
    if (out instanceof Float64Array) {
      const at = inPlace.call(this);
      if (at !== 0) {
        let v = views.get(this);
        if (v === undefined || v.byteOffset !== at || v.buffer !== memory.buffer) {
          const n = names.call(this).length; // allocates in wasm: may grow its memory
          v = new Float64Array(memory.buffer, at, n);
          views.set(this, v);
        }
        if (out.length >= v.length) {
          out.set(v);
          return;
        }
      }
    }
    checked.call(this, out);
  };
  proto.setObservation = function setObservation(channels) {
    views.delete(this);
    setLayout.call(this, channels);
  };
}

for (const value of Object.values(aloft)) {
  if (typeof value === "function" && typeof value.prototype?.free === "function") guard(value);
}

module.exports = require("./aloft.js");
