//! The normals and chart commands, and the neighbour search behind large scenes.

use derivcheck::diff::Method;
use derivcheck::model::random::{rng, uniform_scene};
use derivcheck::model::{Particle, Scene, fields};
use derivcheck::normals::normals_at_particles;
use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("derivcheck-commands-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Above 64 particles the sums run over a cell list built at τ0; at another τ it searches
/// with a margin for the motion since. It must find exactly what a plain sum finds, wherever
/// the scene lies (centred on 0, or with its lowest corner at a small positive offset or far out).
#[test]
fn the_cell_list_finds_every_neighbour_at_any_tau() {
    let centred = uniform_scene(&mut rng(4), 400, 0.9);
    let lowest = |c: usize| centred.particles.iter().map(|p| p.position[c]).fold(f64::INFINITY, f64::min);
    let corner = [lowest(0), lowest(1)];
    for to in [None, Some([0.25, 0.5]), Some([40.0, 60.0])] {
        let shift = to.map_or([0.0; 2], |t: [f64; 2]| [t[0] - corner[0], t[1] - corner[1]]);
        let ps: Vec<Particle> = centred
            .particles
            .iter()
            .enumerate()
            .map(|(i, p)| Particle {
                position: [p.position[0] + shift[0], p.position[1] + shift[1]],
                acceleration: [0.2 * ((i % 7) as f64 - 3.0) / 3.0, 0.1],
                ..*p
            })
            .collect();
        the_cell_list_finds_every_neighbour_in(centred.with_particles(ps));
    }
}

fn the_cell_list_finds_every_neighbour_in(scene: Scene) {
    let k = *scene.kernel();
    for (dt, p) in [(0.0, 3usize), (0.05, 17), (-0.05, 123), (0.1, 399)] {
        let tau = scene.tau0 + dt;
        let r = scene.particles[p].position_at(dt);
        let point = [r[0] + 0.3, r[1] - 0.2];
        let brute: f64 = scene
            .particles
            .iter()
            .map(|q| {
                let rq = q.position_at(dt);
                q.nu * k.w([point[0] - rq[0], point[1] - rq[1]])
            })
            .sum();
        let f = fields(&scene, tau, point[0], point[1]).unwrap();
        // The same ≤ 400 positive terms summed in another order: at most 400 ε apart.
        assert!((f.sigma_star - brute).abs() <= 400.0 * f64::EPSILON * brute, "{} vs {brute}", f.sigma_star);
    }
}

/// The per-scene caches of own densities change nothing: every method's rows are the
/// uncached gradients to the bit, and the three paths agree within their bounds there.
#[test]
fn normals_by_every_method_agree_and_have_the_promised_shape() {
    let scene = uniform_scene(&mut rng(5), 150, 0.8);
    for m in [Method::Analytic, Method::Dual, Method::FdCentral, Method::FdFivePoint, Method::FdRichardson] {
        let rows = normals_at_particles(&scene, m, |_| {});
        assert_eq!(rows.len(), scene.particles.len(), "{}", m.name());
        for (row, p) in rows.iter().zip(&scene.particles) {
            let point = [scene.tau0, p.position[0], p.position[1]];
            assert_eq!(row.as_ref().unwrap().grad, m.gradients(&scene, point).unwrap().grad_T(), "{}", m.name());
        }
    }
    for p in scene.particles.iter().step_by(5) {
        let point = [scene.tau0, p.position[0], p.position[1]];
        assert_eq!(derivcheck::diff::agreement::check_point(&scene, point).unwrap(), vec![]);
    }
    let path = temp("normals.toml");
    std::fs::write(&path, scene.to_toml()).unwrap();
    let (code, out, err) = run(&["normals", "--scene", path.to_str().unwrap(), "--json", "--method", "analytic"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("NaN"));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["method"], "analytic");
    let ps = v["particles"].as_array().unwrap();
    assert_eq!(ps.len(), 150);
    for (i, p) in ps.iter().enumerate() {
        assert_eq!(p["index"], i);
        assert!(p["T"].is_f64() && p["grad"].as_array().unwrap().len() == 3);
        assert!(p["normal"].as_array().is_some_and(|n| n.len() == 3) || p["error"].is_string());
    }
}

/// A ring converging on a particle at its centre, at the speed where compression balances
/// the 1/τ dilution: at the centre particle ∂T = 0 to rounding, so its normal is undefined,
/// and the command says so by name.
#[test]
fn normals_name_an_undefined_normal_instead_of_printing_nan() {
    let with_centre = |u: f64| {
        let mut ps = derivcheck::study::methods::regimes::converging_ring(u).particles;
        ps.push(Particle::new([0.0, 0.0], [0.0, 0.0], 0.1));
        Scene::new(1.3, 0.9, derivcheck::model::Eos::Conformal(derivcheck::model::Conformal { kappa: 2.5 }), ps)
            .unwrap()
    };
    let d_tau_t = |u: f64| derivcheck::diff::dual::gradients(&with_centre(u), [1.3, 0.0, 0.0]).unwrap().grad_T()[0];
    let (mut lo, mut hi) = (0.0, 0.4);
    assert!(d_tau_t(lo) < 0.0 && d_tau_t(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if d_tau_t(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    let path = temp("ring.toml");
    std::fs::write(&path, with_centre(lo).to_toml()).unwrap();
    let (code, out, err) = run(&["normals", "--scene", path.to_str().unwrap(), "--method", "analytic"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.to_lowercase().contains("nan"), "{out}");
    let rows: Vec<&str> = out.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 7);
    assert!(rows[6].contains("undefined: |dT| = 0 to rounding"), "{}", rows[6]);
    assert!(rows[..6].iter().all(|r| r.ends_with("like")), "{out}");
}

#[test]
fn bad_method_and_bad_scene_are_exit_2() {
    let (code, _, _) = run(&["normals", "--scene", "/nonexistent.toml"]);
    assert_eq!(code, 2);
    let path = temp("one.toml");
    std::fs::write(
        &path,
        Scene::new(
            1.0,
            1.0,
            derivcheck::model::Eos::Conformal(derivcheck::model::Conformal { kappa: 1.0 }),
            vec![Particle::new([0.0, 0.0], [0.1, 0.0], 1.0)],
        )
        .unwrap()
        .to_toml(),
    )
    .unwrap();
    let (code, _, err) = run(&["normals", "--scene", path.to_str().unwrap(), "--method", "magic"]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn chart_writes_every_svg() {
    let dir = temp("charts");
    let (code, out, err) = run(&["chart", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let files: Vec<&str> = out.lines().collect();
    assert_eq!(files.len(), 8, "{out}");
    for f in files {
        let svg = std::fs::read_to_string(f).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("</svg>") && !svg.contains("NaN"), "{f}");
    }
}

/// A reader that stops early (`derivcheck read | head`): the process ends as a Unix filter
/// does, by the pipe's signal, never by a panic.
#[test]
fn a_closed_pipe_ends_the_process_without_a_panic() {
    use std::io::Read;
    // `read --json` of the excerpt is ~110 KB, more than a pipe holds (64 KB on Linux): the
    // child is still writing when the pipe closes, however fast it runs.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck"))
        .args(["read", "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.as_mut().unwrap().read_exact(&mut first).unwrap();
    drop(child.stdout.take());
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    let status = child.wait().unwrap();
    assert!(!err.contains("panicked"), "{err}");
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        assert_eq!(status.signal(), Some(libc::SIGPIPE), "{status:?}");
    }
}
