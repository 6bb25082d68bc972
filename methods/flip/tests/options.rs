//! FLIP's own `[method]` keys: parsed and checked by the back end (issue 10 item 4).

use flipmhd::backend::Method;
use flipmhd::scene::{file, resolve, Settings};
use flipmhd_flip::{FlipMethod, Inverse, Options};

const SCENE: &str = "[scene]\ngenerator = \"uniform\"\n[mesh]\nnx = 4\nny = 3\n";

fn settings(sets: &[&str]) -> Settings {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    resolve(&file::parse("test", SCENE, &sets).expect("parses")).expect("resolves").settings
}

fn error(sets: &[&str]) -> String {
    let s = settings(sets);
    FlipMethod.build(&s.method.keys, &s).err().expect("bad input").to_string()
}

#[test]
fn keys_resolve_with_every_default_and_read_back() {
    let s = settings(&["method.inverse=\"series\"", "method.ppc=[2, 4]"]);
    let o = Options::parse(&s.method.keys, &s).unwrap();
    assert_eq!((o.inverse, o.ppc, o.order, o.series_terms), (Inverse::Series, [2, 4], 2, 2));
    let backend = FlipMethod.build(&s.method.keys, &s).unwrap();
    let resolved = backend.options();
    assert_eq!(resolved.len(), 8, "{resolved:?}");
    assert_eq!(Options::parse(&resolved, &s).unwrap(), o);
}

#[test]
fn bad_keys_are_one_line_naming_the_key() {
    let e = error(&["method.steepening=true"]);
    assert!(e.contains("unknown field `steepening`") && !e.contains('\n'), "{e}");
    assert!(error(&["method.order=3"]).contains("method.order = 3"));
    assert!(error(&["method.ppc=[0, 3]"]).contains("method.ppc"));
    assert!(error(&["method.jitter=0.5"]).contains("method.jitter"));
}

#[test]
fn a_mesh_too_small_for_the_spline_order_is_refused() {
    let e = error(&["mesh.nx=2"]);
    assert_eq!(e, "mesh.nx = 2 is too small for B-spline order 2 (needs at least 3 cells)");
    let linear = settings(&["mesh.nx=2", "method.order=1"]);
    assert!(FlipMethod.build(&linear.method.keys, &linear).is_ok());
}
