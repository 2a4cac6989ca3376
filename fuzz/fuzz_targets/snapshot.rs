//! Snapshot reader (`Simulation::restore`): any bytes are restored or refused with an error;
//! a refused snapshot leaves the simulation exactly as it was, and a restored one steps (five times),
//! observes and snapshots again without a panic or a hang, its own snapshot restoring to
//! the same bytes.
//!
//! The checksum at a snapshot's end refuses almost every mutated input before its fields
//! are read, so most inputs are turned into sealed snapshots first: a real snapshot of a
//! small run (RK4 or DOPRI5, a few steps in) with the input's byte patches applied to its
//! body and the checksum made anew, which reaches every field's checks with values close
//! to real ones. The rest are restored as they are.
//!
//! Input: byte 0 picks the integrator (bit 0), whether the input is sealed (bit 1) and how
//! many steps the real snapshot is taken after (bits 2-7); then, sealed, patches of three
//! bytes (a little-endian u16 offset, modulo the body's length, and the byte to write there;
//! offset 0xFFFF appends the byte instead), else the raw bytes.
#![no_main]

use aloft::scenario::{NoFiles, Scenario};
use aloft::sim::{Fnv64, Simulation};
use libfuzzer_sys::fuzz_target;

/// A cannonball with drag, a stop condition and a timed change of its wind, so a snapshot
/// holds stop-condition values, an event index and (DOPRI5) the integrator's carried state.
fn scenario(dopri: bool) -> Scenario {
    let integrator = if dopri {
        r#"{ "method": "dopri5", "rtol": 1e-9, "atol": 1e-9, "max_step": "0.5 s" }"#
    } else {
        r#"{ "method": "rk4", "step": "0.05 s" }"#
    };
    let text = format!(
        r#"{{
        "planet": "wgs84",
        "vehicle": {{
            "mass": "1 slug",
            "inertia": {{ "ixx": "3.6 slug*ft2", "iyy": "3.6 slug*ft2", "izz": "3.6 slug*ft2" }},
            "aero": {{ "model": "constant", "reference_area": "0.1963495 ft2", "span": "0.5 ft",
                      "chord": "0.5 ft", "coefficients": {{ "CD": 0.1 }} }}
        }},
        "initial": {{ "latitude": "0 deg", "longitude": "0 deg", "altitude": "1000 ft",
                     "velocity_ned": ["0 ft/s", "1000 ft/s", "-1000 ft/s"] }},
        "integrator": {integrator},
        "duration": "30 s",
        "output_step": "0.1 s",
        "stop": {{ "when": [{{ "channel": "altitudeMsl_ft", "above": 12000 }}] }}
    }}"#
    );
    Scenario::from_json(&text, &NoFiles).expect("the fuzz target's scenario reads")
}

fn seal(body: &[u8]) -> Vec<u8> {
    let mut h = Fnv64::new();
    h.write(body);
    let mut bytes = body.to_vec();
    bytes.extend_from_slice(&h.finish().to_le_bytes());
    bytes
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let dopri = mode & 1 != 0;
    let mut sim = Simulation::new(scenario(dopri)).expect("the fuzz target's scenario starts");
    let _ = sim.step_n(u64::from(mode >> 2));
    let bytes = if mode & 2 != 0 {
        let real = sim.snapshot();
        let mut body = real[..real.len() - 8].to_vec();
        for patch in rest.chunks_exact(3) {
            let at = usize::from(u16::from_le_bytes([patch[0], patch[1]]));
            if at == usize::from(u16::MAX) {
                body.push(patch[2]);
            } else {
                let n = body.len();
                body[at % n] = patch[2];
            }
        }
        seal(&body)
    } else {
        rest.to_vec()
    };
    let mut fresh = Simulation::new(scenario(dopri)).expect("the fuzz target's scenario starts");
    let before = fresh.snapshot();
    match fresh.restore(&bytes) {
        Err(e) => {
            assert!(e.to_string().starts_with("simulation: snapshot: "), "{e}");
            assert_eq!(
                fresh.snapshot(),
                before,
                "a refused snapshot changed the simulation"
            );
        }
        Ok(()) => {
            let _ = fresh.step_n(5);
            let _ = fresh.outputs();
            let mut obs = vec![0.0; fresh.observation_len()];
            let _ = fresh.observe(&mut obs);
            let _ = fresh.stop();
            let again = fresh.snapshot();
            sim.restore(&again)
                .expect("a snapshot of a restored run restores");
            assert_eq!(sim.snapshot(), again);
        }
    }
});
