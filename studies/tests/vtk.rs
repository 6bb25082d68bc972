//! VTK output (issue 13 item 5): the structured grid, the particles and the time series of a
//! run, read back with `vtkio`, hold exactly the .npy snapshots' values (cell data, vertex data
//! on the grid points, the moved mesh of a Lagrangean run, every particle array).

use std::path::{Path, PathBuf};
use std::process::Command;
use vtkio::model::{Attribute, DataSet, Piece, Vtk};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flipmhd-vtk-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A .npy file of little-endian f64 (format 1.0 or 2.0), as written by the runs.
fn npy(path: &Path) -> Vec<f64> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let (len, start) = if bytes[6] == 1 {
        (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10)
    } else {
        (u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize, 12)
    };
    assert!(String::from_utf8_lossy(&bytes[start..start + len]).contains("'<f8'"));
    bytes[start + len..].chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect()
}

/// Name -> values of a list of VTK attributes.
fn arrays(attributes: Vec<Attribute>) -> Vec<(String, Vec<f64>)> {
    attributes
        .into_iter()
        .map(|a| match a {
            Attribute::DataArray(d) => (d.name.clone(), d.data.cast_into::<f64>().expect("numbers")),
            Attribute::Field { name, .. } => panic!("unexpected field {name}"),
        })
        .collect()
}

fn get<'a>(arrays: &'a [(String, Vec<f64>)], name: &str) -> &'a [f64] {
    &arrays.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no array {name}")).1
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn run(out: &Path, extra: &[&str]) {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flipmhd"));
    c.current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap());
    c.args(["run", "studies/scenes/rt.toml", "--out"]).arg(out);
    for s in ["mesh.nx=8", "mesh.ny=4", "scene.t_end=1.0", "output.snapshots=[0.0, 1.0]", "output.figures=false"].iter().chain(extra) {
        c.args(["--set", s]);
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Check one snapshot directory's VTK files against its .npy files.
fn check_snapshot(dir: &Path, nx: usize, ny: usize, periodic_y: bool, particles: bool) {
    let Vtk { data, .. } = Vtk::import(dir.join("grid.vts")).unwrap();
    let DataSet::StructuredGrid { mut pieces, .. } = data else { panic!("not a structured grid") };
    let Piece::Inline(piece) = pieces.remove(0) else { panic!("not inline") };
    let points: Vec<f64> = piece.points.cast_into().unwrap();
    // Two layers of (nx + 1) x (ny + 1) points: the grid is one cell thick in z.
    let layer = (nx + 1) * (ny + 1);
    assert_eq!(points.len(), 3 * 2 * layer);
    let (cell, point) = (arrays(piece.data.cell), arrays(piece.data.point));
    for name in ["rho", "p", "eint", "vorticity", "bx", "by", "bz", "mx", "my", "mz"] {
        assert_eq!(bits(get(&cell, name)), bits(&npy(&dir.join(format!("{name}.npy")))), "cell {name}");
    }
    let b = get(&cell, "B");
    assert_eq!(bits(&b.iter().step_by(3).copied().collect::<Vec<_>>()), bits(&npy(&dir.join("bx.npy"))));
    // Grid point (i, j) shows mesh vertex (i, j mod ny) where y is periodic.
    let nvx = nx + 1;
    let vertex = |i: usize, j: usize| if periodic_y { (j % ny) * nvx + i } else { j * nvx + i };
    let (x, y) = (npy(&dir.join("x.npy")), npy(&dir.join("y.npy")));
    for name in ["ux", "uy", "uz", "vmass", "az"] {
        let (vtk, npy_v) = (get(&point, name), npy(&dir.join(format!("{name}.npy"))));
        for (k, j, i) in (0..2).flat_map(|k| (0..=ny).flat_map(move |j| (0..=nx).map(move |i| (k, j, i)))) {
            assert_eq!(vtk[k * layer + j * nvx + i].to_bits(), npy_v[vertex(i, j)].to_bits(), "point {name} ({i}, {j}, {k})");
        }
    }
    for j in 0..ny {
        for i in 0..=nx {
            let k = j * nvx + i;
            assert_eq!([points[3 * k], points[3 * k + 1], points[3 * k + 2]], [x[vertex(i, j)], y[vertex(i, j)], 0.0], "point ({i}, {j})");
            let top = 3 * (layer + k);
            assert_eq!([points[top], points[top + 1]], [x[vertex(i, j)], y[vertex(i, j)]], "upper point ({i}, {j})");
            assert!(points[top + 2] > 0.0);
        }
    }
    if particles {
        let Vtk { data, .. } = Vtk::import(dir.join("particles.vtp")).unwrap();
        let DataSet::PolyData { mut pieces, .. } = data else { panic!("not poly data") };
        let Piece::Inline(piece) = pieces.remove(0) else { panic!("not inline") };
        let points: Vec<f64> = piece.points.cast_into().unwrap();
        let px = npy(&dir.join("particle_x.npy"));
        assert_eq!(bits(&points.iter().step_by(3).copied().collect::<Vec<_>>()), bits(&px));
        assert_eq!(piece.verts.expect("one vertex per particle").num_cells(), px.len());
        let data = arrays(piece.data.point);
        for name in ["x", "y", "ux", "uy", "uz", "mass", "eint", "mux", "muy", "muz", "label", "id"] {
            assert_eq!(bits(get(&data, name)), bits(&npy(&dir.join(format!("particle_{name}.npy")))), "particle {name}");
        }
    }
}

#[test]
fn the_vtk_files_of_a_run_hold_the_npy_values_and_the_series_lists_them() {
    let dir = scratch("rt");
    for (method, motion) in [("flip", "eulerian"), ("ppm", "eulerian"), ("flip", "lagrangean")] {
        let out = dir.join(format!("{method}-{motion}"));
        run(&out, &[&format!("method.kind=\"{method}\""), &format!("mesh.motion=\"{motion}\"")]);
        let particles = method == "flip";
        for snap in ["00_t0.0000", "01_t1.0000"] {
            check_snapshot(&out.join("snapshots").join(snap), 8, 4, true, particles);
        }
        let pvd = std::fs::read_to_string(out.join("grid.pvd")).unwrap();
        assert!(pvd.contains("timestep=\"0e0\"") && pvd.contains("file=\"snapshots/01_t1.0000/grid.vts\""), "{pvd}");
        assert_eq!(out.join("particles.pvd").exists(), particles);
        if motion == "lagrangean" {
            // The mesh has moved: the last grid's points are not the first's.
            let x0 = npy(&out.join("snapshots/00_t0.0000/x.npy"));
            let x1 = npy(&out.join("snapshots/01_t1.0000/x.npy"));
            assert!(x0.iter().zip(&x1).any(|(a, b)| a != b));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
