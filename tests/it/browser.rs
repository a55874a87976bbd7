//! The dashboard in a real browser: the real binary on an ephemeral loopback port, Debian's
//! Chromium headless, driven over its DevTools protocol (a WebSocket; ARCHITECTURE.md says why
//! not WebDriver). The test loads `/`, waits for the plots, checks that every panel drew data,
//! changes `foot_separation` and checks the plots changed, sends an invalid mass and checks the
//! field's error, and checks from the browser's own network log that the page asked no host but
//! its own. It checks the figures added for real subjects (the front leg's Fig. 3, the families
//! of Figs. 5, 6, 8 and 9, the infeasible sweep points, this DSP on the portrait), the warnings,
//! the stale marking after an error, and the layout at 400, 420, 1400 and 2560 px (no sideways
//! scrolling, readable text). With `DASHBOARD_SCREENSHOTS=docs` it also writes
//! `docs/dashboard-420.png` and `docs/dashboard-1400.png`.

use crate::common;

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use base64::Engine;
use serde_json::{Value, json};
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

const WAIT: Duration = Duration::from_secs(90);

/// The real binary, serving on a port the OS picked.
struct Server {
    child: Child,
    address: String,
}

impl Server {
    fn start() -> Server {
        // A long deadline: the debug binary fits the example force-plate trace in seconds.
        let (child, address) =
            common::spawn_server(&["--deadline-ms", "300000"], "warn", Stdio::inherit());
        Server { child, address }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// What to do without a browser, in every message that reports one missing.
const HOW_TO_INSTALL: &str = "install Debian's package (`sudo apt-get install -y chromium`), or \
     run `cargo xtask test`, which installs it and then runs every test, or point CHROMIUM at a \
     Chromium or Chrome binary";

/// Where Chromium is: `$CHROMIUM`, else Debian's `/usr/bin/chromium`, else `chromium` or
/// `chromium-browser` on the `PATH`. Missing, the test fails at once saying how to get one.
fn chromium_binary() -> PathBuf {
    if let Some(path) = std::env::var_os("CHROMIUM") {
        let path = PathBuf::from(path);
        assert!(
            path.exists(),
            "the dashboard's browser test needs Chromium, and CHROMIUM={} does not exist: \
             {HOW_TO_INSTALL}",
            path.display()
        );
        return path;
    }
    let debian = Path::new("/usr/bin/chromium");
    if debian.exists() {
        return debian.to_path_buf();
    }
    for name in ["chromium", "chromium-browser"] {
        if let Some(dirs) = std::env::var_os("PATH") {
            for dir in std::env::split_paths(&dirs) {
                let candidate = dir.join(name);
                if candidate.exists() {
                    return candidate;
                }
            }
        }
    }
    panic!(
        "the dashboard's browser test needs Chromium, and there is none (no /usr/bin/chromium, \
         no chromium or chromium-browser on the PATH): {HOW_TO_INSTALL}"
    );
}

/// Headless Chromium with a fresh profile, its DevTools endpoint on a port it picked.
struct Browser {
    child: Child,
    devtools: String,
    _profile: tempfile::TempDir,
}

impl Browser {
    fn start() -> Browser {
        let profile = tempfile::tempdir().expect("a temporary profile directory");
        let mut child = Command::new(chromium_binary())
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--no-first-run",
                "--disable-quic",
                "--disable-dev-shm-usage",
                "--remote-debugging-address=127.0.0.1",
                "--remote-debugging-port=0",
                "--window-size=1400,1000",
            ])
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start Chromium: {e}"));
        // Chromium prints `DevTools listening on ws://…` on stderr; the rest is drained so that
        // it never blocks on a full pipe.
        let stderr = child.stderr.take().unwrap();
        let (found, address) = mpsc::channel();
        std::thread::spawn(move || {
            let mut found = Some(found);
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(url) = line.strip_prefix("DevTools listening on ") {
                    if let Some(found) = found.take() {
                        let _ = found.send(url.trim().to_string());
                    }
                } else if std::env::var_os("BROWSER_TEST_VERBOSE").is_some() {
                    eprintln!("chromium: {line}");
                }
            }
        });
        let devtools = match address.recv_timeout(Duration::from_secs(60)) {
            Ok(url) => url,
            Err(_) => {
                let _ = child.kill();
                panic!("Chromium did not print its DevTools address within 60 s");
            }
        };
        Browser {
            child,
            devtools,
            _profile: profile,
        }
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A DevTools session on one page: commands by id, events kept for later checks.
struct Page {
    socket: WebSocket<MaybeTlsStream<TcpStream>>,
    session: Option<String>,
    next_id: u64,
    events: Vec<Value>,
}

impl Page {
    fn open(browser: &Browser) -> Page {
        let (socket, _) = tungstenite::connect(browser.devtools.as_str())
            .expect("connects to Chromium's DevTools");
        if let MaybeTlsStream::Plain(stream) = socket.get_ref() {
            stream
                .set_read_timeout(Some(Duration::from_secs(60)))
                .unwrap();
        }
        let mut page = Page {
            socket,
            session: None,
            next_id: 0,
            events: Vec::new(),
        };
        let target = page.call("Target.createTarget", json!({"url": "about:blank"}));
        let attached = page.call(
            "Target.attachToTarget",
            json!({"targetId": target["targetId"], "flatten": true}),
        );
        page.session = Some(attached["sessionId"].as_str().unwrap().to_string());
        for domain in ["Network.enable", "Page.enable", "Runtime.enable"] {
            page.call(domain, json!({}));
        }
        page.call(
            "Emulation.setDeviceMetricsOverride",
            json!({"width": 1400, "height": 1000, "deviceScaleFactor": 1, "mobile": false}),
        );
        page
    }

    /// Sends one command and waits for its answer; events that arrive meanwhile are kept.
    fn call(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = json!({"id": id, "method": method, "params": params});
        if let Some(session) = &self.session {
            message["sessionId"] = json!(session);
        }
        self.socket
            .send(Message::text(message.to_string()))
            .expect("sends to DevTools");
        loop {
            let text = match self.socket.read().expect("reads from DevTools") {
                Message::Text(text) => text,
                _ => continue,
            };
            let value: Value = serde_json::from_str(text.as_str()).expect("DevTools sends JSON");
            if value["id"] == json!(id) {
                if let Some(error) = value.get("error") {
                    panic!("{method} failed: {error}");
                }
                return value["result"].clone();
            }
            if value.get("method").is_some() {
                self.events.push(value);
            }
        }
    }

    /// The value of a JavaScript expression in the page (promises awaited).
    fn eval(&mut self, expression: &str) -> Value {
        let result = self.call(
            "Runtime.evaluate",
            json!({"expression": expression, "returnByValue": true, "awaitPromise": true}),
        );
        if let Some(details) = result.get("exceptionDetails") {
            panic!("{expression} threw: {details}");
        }
        result["result"]["value"].clone()
    }

    /// Waits until `expression` is true in the page.
    fn wait_for(&mut self, what: &str, expression: &str) {
        let started = Instant::now();
        while self.eval(expression) != json!(true) {
            if started.elapsed() > WAIT {
                let state = self.eval(
                    "JSON.stringify(document.body && {body: {...document.body.dataset}, \
                     status: document.getElementById('status').textContent})",
                );
                panic!("timed out waiting for {what}; page state {state}");
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// Sets an input's value and fires `input`, as typing would.
    fn set_input(&mut self, id: &str, value: &str) {
        self.eval(&format!(
            "(() => {{ const e = document.getElementById({id:?}); e.focus(); e.value = {value:?}; \
             e.dispatchEvent(new Event('input', {{bubbles: true}})); return true; }})()"
        ));
    }

    fn wait_until_settled(&mut self, solves_before: u64) {
        self.wait_for(
            "the page to finish its requests",
            &format!(
                "document.readyState !== 'loading' && document.body.dataset.state === 'ready' \
                 && document.body.dataset.pending === '0' && Number(document.body.dataset.solves || 0) > {solves_before}"
            ),
        );
    }

    /// Shows the page `width` CSS pixels wide and waits until every plot is drawn at its new
    /// width.
    fn resize(&mut self, width: u32) {
        self.call(
            "Emulation.setDeviceMetricsOverride",
            json!({"width": width, "height": 1000, "deviceScaleFactor": 1, "mobile": false}),
        );
        self.wait_for(
            &format!("the plots drawn {width} px wide"),
            "innerWidth > 0 && [...document.querySelectorAll('svg.plot')].every(s => \
             Math.abs(s.viewBox.baseVal.width - Math.round(s.getBoundingClientRect().width)) <= 1)",
        );
    }

    /// A PNG of the whole page.
    fn screenshot(&mut self) -> Vec<u8> {
        self.eval("document.activeElement && document.activeElement.blur(), true");
        let metrics = self.call("Page.getLayoutMetrics", json!({}));
        let size = &metrics["cssContentSize"];
        let shot = self.call(
            "Page.captureScreenshot",
            json!({
                "format": "png",
                "captureBeyondViewport": true,
                "clip": {"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1},
            }),
        );
        base64::engine::general_purpose::STANDARD
            .decode(shot["data"].as_str().unwrap())
            .unwrap()
    }

    fn solves(&mut self) -> u64 {
        self.eval("Number(document.body.dataset.solves || 0)")
            .as_u64()
            .unwrap()
    }
}

/// Per panel, what it drew: every data path with its points, and the reference lines.
const SNAPSHOT: &str = r#"Object.fromEntries([...document.querySelectorAll('[data-panel]')].map(p => [
  p.dataset.panel,
  {
    paths: [...p.querySelectorAll('svg path.series')]
      .map(e => ({ points: Number(e.dataset.points), d: e.getAttribute('d') })),
    references: [...p.querySelectorAll('svg line.reference')]
      .map(e => [e.getAttribute('x1'), e.getAttribute('y1')].join(',')),
    text: p.innerText,
  }
]))"#;

fn snapshot(page: &mut Page) -> BTreeMap<String, Value> {
    serde_json::from_value(page.eval(SNAPSHOT)).unwrap()
}

/// Data paths with at least two points in `panel`.
fn drawn(snapshot: &BTreeMap<String, Value>, panel: &str) -> usize {
    snapshot[panel]["paths"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["points"].as_u64().unwrap_or(0) >= 2)
        .count()
}

const PLOTTED: [(&str, usize); 7] = [
    ("kinematics", 6), // θ_R, θ_F; θ̇_R, θ̇_F; θ̈_R, θ̈_F (Figs. 2-3)
    ("forces", 3),     // F_R, F_F, the fitted line
    ("powers", 2),     // P_R, P_F
    ("epsilon", 1),    // ε(t_f)
    ("sweep", 11),     // t_f; four total works; four leg works; two constraint figures
    ("phase", 13),     // 80 trajectories by default, the nullclines and this DSP
    ("families", 48),  // six values, one curve each, in eight plots (Figs. 5, 6, 8, 9)
];

#[test]
fn the_dashboard_plots_the_papers_case_follows_its_inputs_and_asks_no_other_host() {
    // The browser first: without one the test fails at once, with only that message.
    chromium_binary();
    let server = Server::start();
    let browser = Browser::start();
    let mut page = Page::open(&browser);
    let origin = format!("http://{}", server.address);
    page.call("Page.navigate", json!({"url": format!("{origin}/")}));

    // The paper's case, plotted.
    page.wait_until_settled(0);

    // The form's defaults, units and bounds are the spec's (the page read /openapi.json), which
    // are the validator's tables.
    let spec: Value = serde_json::from_str(double_support::http::openapi::spec_json()).unwrap();
    let schemas = &spec["components"]["schemas"];
    for (id, schema) in [
        ("gravity", "Params"),
        ("mass", "Params"),
        ("theta_rear_start", "Params"),
        ("theta_dot_rear_start", "Params"),
        ("friction_coefficient", "Params"),
        ("rtol", "Numerics"),
        ("duration_max", "Numerics"),
    ] {
        let property = &schemas[schema]["properties"][id];
        let shown: f64 = page
            .eval(&format!("Number(document.getElementById('{id}').value)"))
            .as_f64()
            .unwrap();
        assert_eq!(Some(shown), property["x-default"].as_f64(), "{id}");
        let title = page.eval(&format!("document.getElementById('{id}').title"));
        assert_eq!(title, property["description"], "{id}");
    }
    let mut unit = |id: &str| {
        page.eval(&format!(
            "document.getElementById('{id}').parentElement.querySelector('.unit').textContent"
        ))
    };
    assert_eq!(unit("gravity"), json!("m/s²"));
    assert_eq!(unit("mass"), json!("kg"));
    assert_eq!(unit("friction_coefficient"), json!("–"));
    assert_eq!(
        page.eval("document.getElementById('theta_dot_rear_start').min"),
        json!("-50")
    );
    let grid = &schemas["PhasePlaneRequest"]["properties"]["theta"]["x-default"];
    let shown = page.eval("Number(document.getElementById('phase-theta-steps').value)");
    assert_eq!(shown, grid["steps"]);

    let before = snapshot(&mut page);
    for (panel, least) in PLOTTED {
        let n = drawn(&before, panel);
        assert!(
            n >= least,
            "panel {panel} drew {n} data paths, expected at least {least}: {}",
            before[panel]
        );
    }
    let summary = before["summary"]["text"].as_str().unwrap();
    assert!(
        summary.contains("feasible: the rear leg never pulls")
            && summary.contains("friction needs μ ≥ 0.475"),
        "{summary}"
    );
    assert!(
        before["powers"]["text"]
            .as_str()
            .unwrap()
            .contains("rear leg"),
        "the work table is missing: {}",
        before["powers"]["text"]
    );
    assert!(
        before["epsilon"]["text"]
            .as_str()
            .unwrap()
            .contains("0.118163 s"),
        "the root is not reported: {}",
        before["epsilon"]["text"]
    );

    the_new_inputs_and_figures_are_there(&mut page, &before);
    the_notation_is_explained_in_the_docs_words(&mut page);
    the_trace_panel_fits_the_example_trace(&mut page);

    // A longer step: every panel redraws. The sweep varies foot_separation itself, so there
    // only the marker of the current value moves; the families vary it too, and are checked
    // against another input below.
    let solves = page.solves();
    page.set_input("foot_separation", "0.9");
    page.wait_until_settled(solves);
    let after = snapshot(&mut page);
    for (panel, least) in PLOTTED {
        assert!(drawn(&after, panel) >= least, "panel {panel} lost its data");
        if panel == "families" {
            continue;
        }
        assert_ne!(
            before[panel], after[panel],
            "panel {panel} did not change with foot_separation"
        );
    }

    // An invalid mass: the service's problem JSON, shown next to the field.
    page.set_input("mass", "-1");
    page.wait_for(
        "the mass field's error",
        "(document.querySelector('[data-error-for=\"params.mass\"]').textContent || '')\
         .includes('must be >= 0.001 kg') && document.body.dataset.pending === '0'",
    );
    assert_eq!(
        page.eval("document.getElementById('mass').getAttribute('aria-invalid')"),
        json!("true")
    );
    let error = page.eval("document.querySelector('[data-error-for=\"params.mass\"]').textContent");
    assert!(
        error.as_str().unwrap().contains("kg"),
        "the message is the service's: {error}"
    );

    // Back to the paper's case: the error goes, the plots come back.
    let solves = page.solves();
    page.set_input("foot_separation", "0.8");
    page.set_input("mass", "70");
    page.wait_until_settled(solves);
    assert_eq!(
        page.eval("document.querySelector('[data-error-for=\"params.mass\"]').textContent"),
        json!("")
    );
    assert_eq!(snapshot(&mut page)["kinematics"], before["kinematics"]);

    // A sweep that reaches into steps too short for a DSP marks those points.
    let sweeps = page.eval("Number(document.body.dataset.sweeps)");
    page.set_input("sweep-start", "0.5");
    page.wait_for(
        "the sweep with points without a DSP",
        &format!(
            "Number(document.body.dataset.sweeps) > {sweeps} && document.body.dataset.pending === '0'"
        ),
    );
    let crosses = page.eval("document.querySelectorAll('#plot-sweep-duration path.cross').length");
    assert!(
        crosses.as_u64().unwrap() >= 1,
        "no no_solution marks: {crosses}"
    );
    let note = page.eval("document.getElementById('sweep-note').textContent");
    assert!(note.as_str().unwrap().contains("without a DSP"), "{note}");
    page.set_input("sweep-start", "0.7");
    page.wait_for(
        "the sweep back on its range",
        &format!(
            "Number(document.body.dataset.sweeps) > {} && document.body.dataset.pending === '0'",
            sweeps.as_u64().unwrap() + 1
        ),
    );

    the_families_follow_their_inputs(&mut page);
    warnings_and_stale_results_are_shown(&mut page);
    infeasible_sweep_points_are_marked(&mut page);
    the_portrait_shows_this_dsp_and_every_path_to_its_end(&mut page);

    // The CSV button asks the service for the same solve as CSV.
    page.eval("document.getElementById('download-csv').click(), true");
    page.wait_for(
        "the CSV download's request",
        "document.body.dataset.pending === '0'",
    );

    // The parameter study: a tornado of elasticities for the current inputs, Sobol bars with
    // their intervals, and the optimiser, whose optimum loads into the form.
    page.wait_for(
        "the tornado of elasticities",
        "Number(document.body.dataset.tornados) >= 1 && document.body.dataset.pending === '0'",
    );
    let bars = page.eval("document.querySelectorAll('#plot-tornado rect.bar').length");
    assert!(bars.as_u64().unwrap() >= 5, "tornado bars: {bars}");
    page.eval("document.getElementById('sobol-run').click(), true");
    page.wait_for(
        "the Sobol indices",
        "Number(document.body.dataset.sobols) >= 1 && document.body.dataset.pending === '0'",
    );
    let sobol = page.eval(
        "[document.querySelectorAll('#plot-sobol rect.bar').length, document.querySelectorAll('#plot-sobol line.whisker').length]",
    );
    assert!(
        sobol[0].as_u64().unwrap() >= 4 && sobol[1].as_u64().unwrap() >= 4,
        "Sobol bars and intervals: {sobol}"
    );
    page.eval("document.getElementById('optimize-run').click(), true");
    page.wait_for(
        "the optimiser",
        "Number(document.body.dataset.optimizations) >= 1 && document.body.dataset.pending === '0'",
    );
    let optimum = page.eval("document.getElementById('optimize-note').textContent");
    assert!(
        optimum
            .as_str()
            .unwrap()
            .starts_with("Optimum: foot_separation = 0.7 m (at a bound)"),
        "{optimum}"
    );
    // The answer's diagnosis in words, and its warnings listed: this optimum is the range's
    // low bound, not an interior minimum.
    assert!(
        optimum
            .as_str()
            .unwrap()
            .contains("Not an interior optimum: it sits on a bound of the range searched"),
        "{optimum}"
    );
    assert_eq!(
        page.eval("document.getElementById('optimize-note').dataset.place"),
        json!("bound")
    );
    let warned = page.eval(
        "[document.getElementById('optimize-warnings').hidden, \
          [...document.querySelectorAll('#optimize-warnings li')].map((li) => li.dataset.code)]",
    );
    assert_eq!(warned[0], json!(false), "{warned}");
    assert!(
        warned[1]
            .as_array()
            .unwrap()
            .contains(&json!("optimum_on_bound")),
        "{warned}"
    );
    let path = page.eval("document.querySelectorAll('#plot-optimize path.series').length");
    assert!(path.as_u64().unwrap() >= 1, "the optimiser's path: {path}");
    let solves = page.solves();
    page.eval("document.getElementById('optimize-load').click(), true");
    page.wait_until_settled(solves);
    assert_eq!(
        page.eval("Number(document.getElementById('foot_separation').value)"),
        json!(0.7)
    );

    // The whole step: the periodic gait of the form's inputs, both feet's forces over the stride
    // and the hip's speed, the double supports shaded.
    page.eval("document.getElementById('gait-run').click(), true");
    page.wait_for(
        "the periodic gait",
        "Number(document.body.dataset.gaits) >= 1 && document.body.dataset.pending === '0'",
    );
    let gait = page.eval("document.getElementById('gait-note').textContent");
    assert!(
        gait.as_str()
            .unwrap()
            .starts_with("Periodic: theta_rear_start = -0.3"),
        "{gait}"
    );
    let drawn_gait = page.eval(
        "[document.querySelectorAll('[data-panel=gait] path.series').length, \
          document.querySelectorAll('#plot-gait-vertical rect').length]",
    );
    assert!(
        drawn_gait[0].as_u64().unwrap() >= 5 && drawn_gait[1].as_u64().unwrap() >= 2,
        "the stride's forces, the hip's speed and the shaded double supports: {drawn_gait}"
    );

    // Everything the page asked for came from its own origin (the browser's network log).
    let requests: Vec<String> = page
        .events
        .iter()
        .filter(|e| e["method"] == "Network.requestWillBeSent")
        .map(|e| e["params"]["request"]["url"].as_str().unwrap().to_string())
        .collect();
    for path in [
        "/",
        "/dashboard/app.js",
        "/dashboard/style.css",
        "/solve",
        "/sweep",
        "/sensitivity",
        "/optimize",
        "/gait",
    ] {
        let url = format!("{origin}{path}");
        assert!(
            requests.contains(&url),
            "no request for {url} in {requests:?}"
        );
    }
    assert!(
        requests.iter().any(|u| u.contains("/phase-plane")),
        "{requests:?}"
    );
    let csv = page.events.iter().any(|e| {
        let request = &e["params"]["request"];
        e["method"] == "Network.requestWillBeSent"
            && request["url"] == json!(format!("{origin}/solve"))
            && request["headers"].as_object().is_some_and(|headers| {
                headers
                    .iter()
                    .any(|(k, v)| k.eq_ignore_ascii_case("accept") && v == "text/csv")
            })
    });
    assert!(
        csv,
        "the CSV button made no `Accept: text/csv` request to /solve"
    );
    let foreign: Vec<&String> = requests
        .iter()
        .filter(|u| !u.starts_with(&format!("{origin}/")) && !u.starts_with("data:"))
        .collect();
    assert!(
        foreign.is_empty(),
        "the page asked other hosts: {foreign:?}"
    );
    let exceptions: Vec<&Value> = page
        .events
        .iter()
        .filter(|e| e["method"] == "Runtime.exceptionThrown")
        .collect();
    assert!(exceptions.is_empty(), "the page threw: {exceptions:?}");

    // Back to the paper's step (the optimum loaded above is the shortest) for the screenshots.
    let solves = page.solves();
    page.set_input("foot_separation", "0.8");
    page.wait_until_settled(solves);

    // Every width from a phone's to a wide screen's: no sideways scrolling, readable text; and
    // the screenshots of docs/ at 420 px and 1400 px, always taken (so that taking them is
    // tested), written when DASHBOARD_SCREENSHOTS names a directory.
    for width in [400, 420, 1400, 2560] {
        page.resize(width);
        let layout = page.eval(LAYOUT);
        assert!(
            layout["scroll_width"].as_f64().unwrap() <= f64::from(width),
            "at {width} px the page scrolls sideways: {layout}"
        );
        assert!(
            layout["smallest_svg_text"].as_f64().unwrap() >= 10.0,
            "at {width} px a plot's text is smaller than 10 px: {layout}"
        );
        assert!(
            layout["smallest_html_text"].as_f64().unwrap() >= 12.0,
            "at {width} px some text is smaller than 12 px: {layout}"
        );
        assert!(
            layout["overflowing"].as_array().unwrap().is_empty(),
            "at {width} px elements stick out of the page: {layout}"
        );
        if width == 420 || width == 1400 {
            let png = page.screenshot();
            assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
            if let Some(dir) = std::env::var_os("DASHBOARD_SCREENSHOTS") {
                let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
                std::fs::create_dir_all(&dir).unwrap();
                let path = dir.join(format!("dashboard-{width}.png"));
                std::fs::write(&path, &png).unwrap();
                eprintln!("wrote {}", path.display());
            }
        }
    }
    let exceptions: Vec<&Value> = page
        .events
        .iter()
        .filter(|e| e["method"] == "Runtime.exceptionThrown")
        .collect();
    assert!(exceptions.is_empty(), "the page threw: {exceptions:?}");
}

/// The page's width, its smallest text (a plot's, as drawn on screen, and the page's own) and
/// the elements wider than the viewport.
const LAYOUT: &str = r#"(() => {
  const svgText = [...document.querySelectorAll('svg.plot text')]
    .map(t => t.getBoundingClientRect().height).filter(h => h > 0);
  const html = [...document.querySelectorAll('body *')]
    .filter(e => !e.closest('svg') && !['SUB', 'SUP', 'OPTION', 'SCRIPT', 'STYLE'].includes(e.tagName)
      && [...e.childNodes].some(n => n.nodeType === 3 && n.textContent.trim()) && e.getClientRects().length)
    .map(e => parseFloat(getComputedStyle(e).fontSize));
  const overflowing = [...document.querySelectorAll('body *')]
    .filter(e => { const r = e.getBoundingClientRect(); return r.width > 0 && r.right > innerWidth + 0.5; })
    .map(e => e.tagName + (e.id ? '#' + e.id : ''));
  return {
    width: innerWidth,
    scroll_width: document.documentElement.scrollWidth,
    smallest_svg_text: Math.min(...svgText),
    smallest_html_text: Math.min(...html),
    overflowing: overflowing.slice(0, 10),
  };
})()"#;

/// The inputs that follow the body, the front leg's figure and the families, as the page
/// first shows them.
/// The plots' symbols (θ, θ̇, F_iSSP, ε, …) are explained on the page, each in words and with
/// its unit, in the words of docs/model.md and docs/guide.md.
fn the_notation_is_explained_in_the_docs_words(page: &mut Page) {
    let shown = page.eval(
        "(() => { const n = document.getElementById('notation'); \
          return {open: n.open, height: n.getBoundingClientRect().height, \
            entries: [...n.querySelectorAll('dt')].map(dt => [dt.innerText, dt.nextElementSibling.innerText])}; })()",
    );
    assert_eq!(shown["open"], true, "{shown}");
    assert!(shown["height"].as_f64().unwrap() > 100.0, "{shown}");
    let entries: BTreeMap<String, String> = shown["entries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e[0].as_str().unwrap().to_string(),
                e[1].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let docs = [
        include_str!("../../docs/model.md"),
        include_str!("../../docs/guide.md"),
    ]
    .concat()
    .split_whitespace()
    .collect::<Vec<_>>()
    .join(" ");
    // (symbol as the page shows it, its unit, a phrase the docs use for it)
    for (symbol, unit, words) in [
        (
            "θR, θF",
            "rad",
            "the rear leg leans forward with a negative angle",
        ),
        ("θ̇, θ̈", "rad/s", "angular velocity"),
        ("FR, FF", "N", "positive when the leg pushes"),
        (
            "FiSSP",
            "N",
            "the force the next single support starts with",
        ),
        ("tf", "s", "duration"),
        ("ε(tf)", "rad", "the miss"),
    ] {
        let text = entries
            .get(symbol)
            .unwrap_or_else(|| panic!("no {symbol} in the notation: {entries:?}"));
        let has_unit = text
            .split(|c: char| !c.is_alphanumeric() && c != '/' && c != '²')
            .any(|w| w == unit);
        assert!(has_unit, "{symbol}: no unit {unit} in {text}");
        assert!(text.contains(words), "{symbol}: {text} lacks {words:?}");
        assert!(docs.contains(words), "the docs do not say {words:?}");
    }
}

/// The trace panel: the example trace posted to `/fit` as CSV, drawn with its DSPs shaded and
/// heel strikes marked, one DSP with its line and the model, and the figures in the note.
fn the_trace_panel_fits_the_example_trace(page: &mut Page) {
    page.eval("document.getElementById('trace-example').click(), true");
    page.wait_for(
        "the example trace fitted",
        "Number(document.body.dataset.fits || 0) >= 1",
    );
    // The first eight seconds hold six or seven DSPs of the 45.
    let spans = page.eval("document.querySelectorAll('#plot-trace rect.span').length");
    assert!((5..=8).contains(&spans.as_u64().unwrap()), "{spans}");
    let series = page.eval("document.querySelectorAll('#plot-trace-dsp path.series').length");
    assert_eq!(series, json!(2), "the line and the model");
    let note = page.eval("document.getElementById('trace-note').textContent");
    let note = note.as_str().unwrap();
    for words in [
        "46 stances",
        "stride 1.2007 s",
        "DSP 0.1501 s (45 DSPs",
        "R² 0.972 on average",
        "not linear within the noise",
    ] {
        assert!(note.contains(words), "{note:?} lacks {words:?}");
    }
    assert!(
        page.eval("document.getElementById('trace-error').textContent")
            .as_str()
            .unwrap()
            .is_empty()
    );
    // With a walking speed and the step length left to the stride: the periodic gait at the
    // measured stride beside the fit (docs/fit.md's figures at 1.0 m/s).
    assert!(!note.contains("periodic gait"), "{note:?}");
    page.eval(
        "(() => { document.getElementById('trace-step').value = ''; \
         const speed = document.getElementById('trace-speed'); speed.value = '1.0'; \
         speed.dispatchEvent(new Event('change')); return true; })()",
    );
    page.wait_for(
        "the example trace fitted at 1.0 m/s",
        "Number(document.body.dataset.fits || 0) >= 2",
    );
    let note = page.eval("document.getElementById('trace-note').textContent");
    let note = note.as_str().unwrap();
    for words in [
        "The periodic gait at 1 m/s (step 0.6003 m, DSP 25.0 % of the step)",
        "θ_Ri -0.2258 rad, V_i 1.1063 m/s, θ_Ff 0.2285 rad, F_iSSP 985.2 N",
        "stride 1.2007 s against 1.2007 s measured, DSP 0.1501 s against 0.1501 s.",
    ] {
        assert!(note.contains(words), "{note:?} lacks {words:?}");
    }
    page.eval(
        "(() => { document.getElementById('trace-step').value = '0.6'; \
         const speed = document.getElementById('trace-speed'); speed.value = ''; \
         speed.dispatchEvent(new Event('change')); return true; })()",
    );
    page.wait_for(
        "the example trace fitted again without a speed",
        "Number(document.body.dataset.fits || 0) >= 3",
    );
}

fn the_new_inputs_and_figures_are_there(page: &mut Page, before: &BTreeMap<String, Value>) {
    // Hip speed and body weights are the defaults, each shown in the other unit too.
    assert_eq!(
        page.eval("document.querySelector('input[name=start_rate]:checked').value"),
        json!("speed_start")
    );
    assert_eq!(
        page.eval("document.querySelector('input[name=front_force_mode]:checked').value"),
        json!("body_weights")
    );
    assert_eq!(
        page.eval("document.getElementById('front_force_bw').value"),
        json!("1.02916")
    );
    let derived = page.eval("document.getElementById('forces-derived').textContent");
    assert!(
        derived
            .as_str()
            .unwrap()
            .contains("FiSSP = 720.412 N = 1.0292 × m g"),
        "{derived}"
    );
    let rate = page.eval("document.getElementById('start-rate-derived').textContent");
    assert!(rate.as_str().unwrap().contains("-1.0854 rad/s"), "{rate}");
    let summary = before["summary"]["text"].as_str().unwrap();
    assert!(summary.contains("720.412 (1.0292 × m g)"), "{summary}");
    // Fig. 3: the front leg's rate and acceleration beside the rear's.
    let labels = page.eval(
        "[...document.querySelectorAll('#plot-rate path.series, #plot-accel path.series')].map(p => p.dataset.label)",
    );
    for label in ["θ̇_F front", "θ̈_F front", "θ̇_R rear"] {
        assert!(
            labels.as_array().unwrap().contains(&json!(label)),
            "{labels}"
        );
    }
    // The families: one curve per value in each of the eight plots, a legend by value.
    let families = page.eval(
        "[...document.querySelectorAll('[data-panel=families] svg.plot')].map(svg =>          new Set([...svg.querySelectorAll('path.series')].filter(p => Number(p.dataset.points) > 50)         .map(p => p.dataset.family)).size)",
    );
    assert_eq!(families, json!([6, 6, 6, 6, 6, 6, 6, 6]));
    let legend = page.eval("document.getElementById('families-legend').innerText");
    assert!(
        legend.as_str().unwrap().contains("L = 0.7 m")
            && legend.as_str().unwrap().contains("L = 1.2 m"),
        "{legend}"
    );
    // Each value's curve differs from the next in colour and dash pattern.
    let styles = page.eval(
        "[...document.querySelectorAll('#plot-family-force-rear path.series')].map(p =>          p.getAttribute('stroke') + ' ' + p.getAttribute('stroke-dasharray'))",
    );
    let styles: Vec<&str> = styles
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    for pair in styles.windows(2) {
        let (a, b) = (
            pair[0].split_once(' ').unwrap(),
            pair[1].split_once(' ').unwrap(),
        );
        assert!(a.0 != b.0 && a.1 != b.1, "{styles:?}");
    }
}

/// The families change with the values asked for and with the fixed inputs (a heavier body has
/// larger forces).
fn the_families_follow_their_inputs(page: &mut Page) {
    let families = |page: &mut Page| page.eval("Number(document.body.dataset.families || 0)");
    let forces = |page: &mut Page| {
        // The paths and the axis labels: with the start given as a speed and the front force in
        // body weights, a heavier body scales every force by the same factor, which an
        // auto-scaled plot draws with the same paths on a relabelled axis.
        page.eval("[...document.querySelectorAll('#plot-family-force-rear path.series')].map(p => p.getAttribute('d')).concat([...document.querySelectorAll('#plot-family-force-rear text')].map(t => t.textContent))")
    };
    let before = forces(page);
    let count = families(page);
    page.set_input("families-values", "0.75, 0.95");
    page.wait_for(
        "the families of two values",
        &format!("Number(document.body.dataset.families) > {count} && document.body.dataset.pending === '0'"),
    );
    let two = forces(page);
    let paths =
        page.eval("document.querySelectorAll('#plot-family-force-rear path.series').length");
    assert_eq!(paths, 2, "{two}");
    assert_ne!(two, before);
    let count = families(page);
    page.set_input("mass", "90");
    page.wait_for(
        "the families of a heavier body",
        &format!("Number(document.body.dataset.families) > {count} && document.body.dataset.pending === '0'"),
    );
    assert_ne!(forces(page), two);
    let count = families(page);
    page.set_input("mass", "70");
    page.set_input("families-values", "0.7, 0.8, 0.9, 1.0, 1.1, 1.2");
    page.wait_for(
        "the families back",
        &format!("Number(document.body.dataset.families) > {count} && document.body.dataset.pending === '0'"),
    );
}

/// The paper's newtons with another body are warned about, next to the input; an input without
/// a DSP leaves every earlier result visibly stale, the verdict included.
fn warnings_and_stale_results_are_shown(page: &mut Page) {
    page.eval(
        "(() => { const r = document.querySelector('input[name=front_force_mode][value=newtons]');          r.checked = true; r.dispatchEvent(new Event('input', {bubbles: true})); return true; })()",
    );
    let solves = page.solves();
    page.set_input("mass", "85");
    page.wait_until_settled(solves);
    let warnings =
        page.eval("[...document.querySelectorAll('#solve-warnings li')].map(li => li.textContent)");
    let first = warnings[0].as_str().unwrap_or_default();
    assert!(
        first.contains("front_force_end_for_paper_body")
            && first.contains("\"constant_height\" gives 893.74 N"),
        "{warnings}"
    );
    assert_eq!(
        page.eval("document.getElementById('front_force_end').classList.contains('warned')"),
        json!(true)
    );
    let families = page.eval("document.getElementById('families-warnings').hidden");
    assert_eq!(families, json!(false), "the families use the same newtons");
    // Back to body weights: no warning at 85 kg.
    page.eval(
        "(() => { const r = document.querySelector('input[name=front_force_mode][value=body_weights]');          r.checked = true; r.dispatchEvent(new Event('input', {bubbles: true})); return true; })()",
    );
    let solves = page.solves();
    page.set_input("mass", "70");
    page.wait_until_settled(solves);
    assert_eq!(
        page.eval("document.getElementById('solve-warnings').hidden"),
        json!(true)
    );

    // No DSP: every panel of the last solve is stale, the green verdict faded and grey (the
    // families set their own foot separations, so they still answer).
    page.set_input("foot_separation", "0.3");
    page.wait_for(
        "the stale panels",
        "document.body.dataset.solve === 'error' && document.body.dataset.pending === '0'",
    );
    let stale = page.eval(
        "['summary', 'kinematics', 'forces', 'powers', 'epsilon', 'phase', 'sweep', 'families'].map(name => {          const p = document.querySelector(`[data-panel=${name}]`);          const banner = p.querySelector('.stale-banner');          return p.classList.contains('stale') && banner && !banner.hidden; })",
    );
    assert_eq!(
        stale,
        json!([true, true, true, true, true, true, false, false])
    );
    let verdict = page.eval(
        "(() => { const s = getComputedStyle(document.getElementById('verdict')); return [s.opacity, s.filter]; })()",
    );
    assert_eq!(verdict, json!(["0.35", "grayscale(1)"]));
    let banner =
        page.eval("document.querySelector('[data-panel=summary] .stale-banner').textContent");
    assert!(
        banner.as_str().unwrap().contains("below the 0.6498 m"),
        "{banner}"
    );
    let solves = page.solves();
    page.set_input("foot_separation", "0.8");
    page.wait_until_settled(solves);
    page.wait_for(
        "every panel fresh again",
        "document.querySelectorAll('.panel.stale').length === 0 && document.body.dataset.pending === '0'",
    );
}

/// A friction coefficient too small for the longer steps: those sweep points are solved but
/// infeasible, and marked so (a shaded span, open triangles).
fn infeasible_sweep_points_are_marked(page: &mut Page) {
    let sweeps = page.eval("Number(document.body.dataset.sweeps)");
    page.set_input("friction_coefficient", "0.5");
    page.wait_for(
        "the sweep with infeasible points",
        &format!("Number(document.body.dataset.sweeps) > {sweeps} && document.body.dataset.pending === '0'"),
    );
    let marks = page.eval(
        "[document.querySelectorAll('#plot-sweep-duration rect.span.infeasible').length,           document.querySelectorAll('#plot-sweep-duration path.triangle').length,           document.getElementById('sweep-note').textContent]",
    );
    assert!(marks[0].as_u64().unwrap() >= 1, "{marks}");
    assert!(marks[1].as_u64().unwrap() >= 1, "{marks}");
    assert!(marks[2].as_str().unwrap().contains("infeasible"), "{marks}");
    let legend = page.eval("document.querySelector('#plot-sweep-duration .legend').textContent");
    assert!(
        legend.as_str().unwrap().contains("solved, infeasible"),
        "{legend}"
    );
    let sweeps = page.eval("Number(document.body.dataset.sweeps)");
    page.set_input("friction_coefficient", "1");
    page.wait_for(
        "the sweep back",
        &format!("Number(document.body.dataset.sweeps) > {sweeps} && document.body.dataset.pending === '0'"),
    );
}

/// The portrait has this DSP's trajectory and start state on it, both moving with the inputs,
/// and every trajectory inside the plot to its last point.
fn the_portrait_shows_this_dsp_and_every_path_to_its_end(page: &mut Page) {
    let overlay = |page: &mut Page| {
        page.eval(
            "(() => { const p = document.querySelector('#plot-phase path.series.overlay');              return p && [Number(p.dataset.points), p.getAttribute('d'),              document.querySelectorAll('#plot-phase path.diamond').length]; })()",
        )
    };
    let before = overlay(page);
    assert!(before[0].as_u64().unwrap() >= 2, "{before}");
    assert!(before[2].as_u64().unwrap() >= 1, "{before}");
    let inside = page.eval(
        "(() => { const svg = document.getElementById('plot-phase');          const box = svg.querySelector('clipPath rect');          const [x0, y0] = [Number(box.getAttribute('x')), Number(box.getAttribute('y'))];          const [x1, y1] = [x0 + Number(box.getAttribute('width')), y0 + Number(box.getAttribute('height'))];          return [...svg.querySelectorAll('path.series')].every(p => {            const n = p.getAttribute('d').match(/-?[0-9.]+/g).map(Number);            for (let i = 0; i + 1 < n.length; i += 2) {              if (n[i] < x0 - 0.5 || n[i] > x1 + 0.5 || n[i + 1] < y0 - 0.5 || n[i + 1] > y1 + 0.5) return false; }            return true; }); })()",
    );
    assert_eq!(inside, json!(true), "a portrait path leaves the plot");
    // The outcomes differ in line style as well as colour.
    let dashes = page.eval(
        "new Set([...document.querySelectorAll('#plot-phase .legend line')].map(l => l.getAttribute('stroke-dasharray'))).size",
    );
    assert!(dashes.as_u64().unwrap() >= 3, "{dashes}");
    let solves = page.solves();
    page.set_input("speed_start", "1.3");
    page.wait_until_settled(solves);
    page.wait_for("the portrait", "document.body.dataset.pending === '0'");
    assert_ne!(
        overlay(page),
        before,
        "this DSP did not move on the portrait"
    );
    let solves = page.solves();
    page.set_input("speed_start", "1.2");
    page.wait_until_settled(solves);
}
