//! Scenario reader: any bytes are read or refused with an error naming the field; a
//! scenario that is read starts (trimming if it says so) and takes a few steps, or fails
//! with an error, without a panic or a hang. No model files are served: a scenario naming a
//! DAVE-ML file is refused with an error (the DAVE-ML reader has a target of its own).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let scenario = match aloft::scenario::Scenario::from_json(text, &aloft::scenario::NoFiles) {
        Ok(s) => s,
        Err(e) => {
            // Refused as a scenario, saying what is wrong.
            assert!(
                matches!(&e, aloft::Error::Scenario { message, .. } if !message.trim().is_empty()),
                "a scenario refused with {e:?}"
            );
            return;
        }
    };
    if let Ok(mut sim) = aloft::sim::Simulation::new(scenario) {
        let _ = sim.step_n(5);
        let _ = sim.outputs();
        let _ = sim.recorder().to_csv();
        sim.reset();
    }
});
