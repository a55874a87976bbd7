//! Request decoding and validation of every computing endpoint on arbitrary bytes: every body
//! is either prepared or rejected with a 400/422 problem, never a panic. `/fit` reads its body
//! twice, as its JSON request and as a CSV upload (with no query settings).
#![no_main]

use double_support_wire::fit::FitSettings;
use double_support_wire::{
    Endpoint, PreparedFit, PreparedGait, PreparedOptimize, PreparedPhasePlane, PreparedSensitivity,
    PreparedSolve, PreparedSweep,
};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|body: &[u8]| {
    for result in [
        PreparedSolve::prepare(body).map(|_| ()),
        PreparedSweep::prepare(body).map(|_| ()),
        PreparedPhasePlane::prepare(body).map(|_| ()),
        PreparedSensitivity::prepare(body).map(|_| ()),
        PreparedOptimize::prepare(body).map(|_| ()),
        PreparedGait::prepare(body).map(|_| ()),
        PreparedFit::prepare(body).map(|_| ()),
        PreparedFit::from_csv(body, FitSettings::default()).map(|_| ()),
    ] {
        if let Err(error) = result {
            let status = error.problem().status;
            assert!(
                status == 400 || status == 422,
                "a body is rejected with {status}: {error:?}"
            );
        }
    }
});
