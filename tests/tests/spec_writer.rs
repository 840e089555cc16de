//! The one spec writer against the one reader: every spec of the project written and read back
//! is the same spec (every quantity, rotation, formula, name and text), and writing it again
//! gives the same text. (Every imported URDF's spec is checked the same way by the import
//! itself before it is printed, and read back by tests/robots.rs.)

use leg_codegen::Spec;
use leg_codegen::spec::write::{Notes, Placement};
use leg_codegen::spec::{FormulaValue, Gravity};
use std::path::{Path, PathBuf};

/// Every quantity and text of `a` and `b` equal.
fn assert_same(a: &Spec, b: &Spec, what: &str) {
    assert_eq!((&a.name, &a.description), (&b.name, &b.description), "{what}: name");
    let params = |s: &Spec| {
        s.parameters
            .iter()
            .map(|p| (p.name.clone(), p.value, p.unit.clone(), p.doc.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(params(a), params(b), "{what}: parameters");
    assert_eq!(a.gravity(), b.gravity(), "{what}: gravity");
    assert_eq!(
        matches!(a.body.gravity, Gravity::Down(_)),
        matches!(b.body.gravity, Gravity::Down(_)),
        "{what}: gravity form"
    );
    assert_eq!(a.body.base, b.body.base, "{what}: base");
    assert_eq!(a.vector(&a.body.shoulder), b.vector(&b.body.shoulder), "{what}: shoulder");
    assert_eq!(a.links.len(), b.links.len(), "{what}: links");
    for (i, (x, y)) in a.links.iter().zip(&b.links).enumerate() {
        let w = format!("{what}: link {}", i + 1);
        assert_eq!(x.name, y.name, "{w} name");
        assert_eq!(a.rotation(x), b.rotation(y), "{w} rotation");
        assert_eq!(x.axis, y.axis, "{w} axis");
        assert_eq!(a.vector(&x.tip), b.vector(&y.tip), "{w} tip");
        assert_eq!(a.vector(&x.com), b.vector(&y.com), "{w} com");
        assert_eq!(a.value(&x.mass), b.value(&y.mass), "{w} mass");
        let inertia = |s: &Spec, m: &[[leg_codegen::spec::Quantity; 3]; 3]| m.map(|r| r.map(|q| s.value(&q)));
        assert_eq!(inertia(a, &x.inertia), inertia(b, &y.inertia), "{w} inertia");
        assert_eq!(x.inertia_accepted, y.inertia_accepted, "{w} inertia_accepted");
        let spring = |s: &Spec, l: &leg_codegen::spec::Link| {
            l.spring.as_ref().map(|p| [s.value(&p.stiffness), s.value(&p.rest_angle), s.value(&p.damping)])
        };
        assert_eq!(spring(a, x), spring(b, y), "{w} spring");
        let limits =
            |s: &Spec, l: &leg_codegen::spec::Link| l.limits.map(|[lo, hi]| [s.value(&lo), s.value(&hi)]);
        assert_eq!(limits(a, x), limits(b, y), "{w} limits");
    }
    let inputs =
        |s: &Spec| s.inputs.iter().map(|i| (i.name.clone(), i.size, i.doc.clone())).collect::<Vec<_>>();
    assert_eq!(inputs(a), inputs(b), "{what}: inputs");
    fn same_value(x: &FormulaValue, y: &FormulaValue) -> bool {
        match (x, y) {
            (FormulaValue::Expr(f), FormulaValue::Expr(g)) => f.ast == g.ast,
            (FormulaValue::List(u, _), FormulaValue::List(v, _)) => {
                u.len() == v.len() && u.iter().zip(v).all(|(p, q)| same_value(p, q))
            }
            _ => false,
        }
    }
    for (list, (u, v)) in
        [("definitions", (&a.definitions, &b.definitions)), ("outputs", (&a.outputs, &b.outputs))]
    {
        assert_eq!(u.len(), v.len(), "{what}: {list}");
        for (p, q) in u.iter().zip(v) {
            assert_eq!(
                (&p.name, &p.eq, &p.doc, &p.unchecked),
                (&q.name, &q.eq, &q.doc, &q.unchecked),
                "{what}: {list}"
            );
            assert!(same_value(&p.value, &q.value), "{what}: {list} `{}`", p.name);
        }
    }
}

fn specs() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = Vec::new();
    for dir in ["../specs", "specs", "tests/golden", "../fuzz/seeds/pipeline"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(root.join(dir))
            .expect("a directory of specs")
            .map(|e| e.expect("an entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
            .collect();
        files.sort();
        all.extend(files);
    }
    all
}

#[test]
fn every_spec_reads_back_as_written() {
    let mut written = 0;
    for path in specs() {
        let Ok(spec) = leg_codegen::load_spec(&path) else { continue }; // the seeds of bad specs
        for placement in [Placement::Tips, Placement::Origins] {
            let text = spec.to_yaml(placement, &Notes::default());
            let what = format!("{} ({placement:?})", path.display());
            let back =
                leg_codegen::parse_spec(&text, &path).unwrap_or_else(|e| panic!("{what}: {e}\n{text}"));
            assert_same(&spec, &back, &what);
            assert_eq!(back.to_yaml(placement, &Notes::default()), text, "{what}: a second write");
            written += 1;
        }
    }
    assert!(written >= 20, "{written} specs written");
}
