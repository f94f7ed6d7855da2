//! `derivcheck normals`: T, ∂_μT and the covariant unit normal at every particle at τ0.

use super::Failure;
use crate::diff::Method;
use crate::diff::normals::normals_at_particles;
use crate::model::Scene;
use serde_json::{Value, json};
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// Progress goes to stderr once a run has taken this long.
const PROGRESS_AFTER_SECONDS: f64 = 1.0;

pub fn run(scene_path: &Path, method: Method, as_json: bool) -> Result<(), Failure> {
    let start = Instant::now();
    let scene = Scene::load(scene_path)?;
    let n = scene.particles.len();
    let loaded = start.elapsed().as_secs_f64();
    if loaded > PROGRESS_AFTER_SECONDS {
        eprintln!("derivcheck: read {n} particles from {} in {loaded:.1} s", scene_path.display());
    }
    let rows = normals_at_particles(&scene, method, |done| {
        if start.elapsed().as_secs_f64() > PROGRESS_AFTER_SECONDS {
            eprintln!("derivcheck: normals: {done}/{n} particles");
        }
    });
    // The whole answer lost: say why once, exit 2.
    if let Some(Err(first)) = rows.first().filter(|_| rows.iter().all(|r| r.is_err())) {
        return Err(Failure {
            message: format!("{}: the normal is undefined at every particle ({first})", scene_path.display()),
            code: 2,
        });
    }
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let write_err = |e: std::io::Error| Failure { message: format!("writing output: {e}"), code: 2 };
    if as_json {
        let particles: Vec<Value> = rows
            .iter()
            .enumerate()
            .map(|(i, r)| match r {
                Ok(p) => match &p.normal {
                    Ok(nm) => json!({"index": i, "T": p.T, "grad": p.grad, "normal": nm.n, "timelike": nm.timelike}),
                    Err(e) => json!({"index": i, "T": p.T, "grad": p.grad, "normal": null, "error": e.to_string()}),
                },
                Err(e) => json!({"index": i, "T": null, "grad": null, "normal": null, "error": e.to_string()}),
            })
            .collect();
        serde_json::to_writer(&mut out, &json!({"method": method.name(), "tau": scene.tau0, "particles": particles}))
            .map_err(|e| Failure { message: format!("writing output: {e}"), code: 2 })?;
        writeln!(out).map_err(write_err)?;
    } else {
        writeln!(out, "# method {}, tau0 = {:?}, {n} particles", method.name(), scene.tau0).map_err(write_err)?;
        writeln!(out, "# index T d_tau_T d_x_T d_y_T n_tau n_x n_y kind").map_err(write_err)?;
        for (i, r) in rows.iter().enumerate() {
            let line = match r {
                Ok(p) => {
                    let head = format!("{i} {:.12e} {:.12e} {:.12e} {:.12e}", p.T, p.grad[0], p.grad[1], p.grad[2]);
                    match &p.normal {
                        Ok(nm) => format!(
                            "{head} {:.12e} {:.12e} {:.12e} {}",
                            nm.n[0],
                            nm.n[1],
                            nm.n[2],
                            if nm.timelike { "timelike" } else { "spacelike" }
                        ),
                        Err(e) => format!("{head} - - - undefined: {e}"),
                    }
                }
                Err(e) => format!("{i} - - - - - - - undefined: {e}"),
            };
            writeln!(out, "{line}").map_err(write_err)?;
        }
    }
    out.flush().map_err(write_err)?;
    if start.elapsed().as_secs_f64() > PROGRESS_AFTER_SECONDS {
        eprintln!("derivcheck: normals: done, {n} particles in {:.1} s", start.elapsed().as_secs_f64());
    }
    Ok(())
}
