//! Evidence for docs/errata.md: each printed formula of the paper, put back into the spec in
//! place of the corrected one, against the Newton–Euler reference. The printed form must fail
//! (residual > 1e-3 of the output's scale) and the corrected form pass (≤ 1e-10).
//! `cargo test -p leg-tests --test errata -- --nocapture` prints the table the errata quote.

use leg_codegen::Form;
use leg_codegen::validate::check::{OutputCheck, Settings, check};
use leg_tests::wright;

/// (erratum id, definition, the printed form in the spec's names, the output that shows it)
const PRINTED: &[(&str, &str, &str, &str)] = &[
    (
        "E1",
        "n",
        "[dot(A01 * [0, 1, 0], e13), dot(A01 * [0, 1, 0], e11), dot(A01 * [0, 1, 0], e12)]",
        "gravity_terms",
    ),
    ("E2", "F_G", "fg", "ground_torques_body"),
    (
        "E4",
        "h11",
        "I1_11 + I1_11 * C2.powi(2) + I1_22 * S2.powi(2) + m1 * alpha_11.powi(2) + I2_11 * C23.powi(2) + I2_22 * S23.powi(2) + m3 * (beta_11 + alpha_12).powi(2) + I3_11 * C234.powi(2) + I4_22 * S234.powi(2) + m4 * (beta_11 + beta_12 + alpha_13).powi(2)",
        "mass_matrix",
    ),
    (
        "E4",
        "h23",
        "J2 + m4 * L3.powi(2) + (m1 * x_C1 + m4 * L3) * gamma_23 + m4 * x_C4 * (2 * gamma_21 + gamma_22)",
        "mass_matrix",
    ),
    ("E4", "h24", "J1 + m4 * x_C4 * (gamma_22 + gamma_23)", "mass_matrix"),
    (
        "E5",
        "b12",
        "K1 + K2 + K3 + 2 * m2 * alpha_11 * alpha_21 + 2 * m3 * r3_12 * (beta_21 + alpha_22) + 2 * m4 * r4_12 * (beta_21 + beta_22 + alpha_23)",
        "velocity_matrix",
    ),
    (
        "E5",
        "b13",
        "K2 + K3 + 2 * m3 * r3_12 * alpha_22 + 2 * m4 * r4_12 * (beta_22 + alpha_23)",
        "velocity_matrix",
    ),
    ("E5", "b14", "K3 + 2 * m4 * r4_12 * alpha_22", "velocity_matrix"),
    (
        "E6",
        "b21",
        "(K1 + K2 + K3) / 4 - m2 * alpha_11 * alpha_21 - m3 * r3_12 * (beta_21 + alpha_22) - m4 * r4_12 * (beta_21 + beta_22 + alpha_23)",
        "velocity_matrix",
    ),
    (
        "E6",
        "b31",
        "(K2 + K3) / 5 - m3 * r3_12 * alpha_22 - m4 * r4_12 * (beta_22 + alpha_23)",
        "velocity_matrix",
    ),
    ("E7", "b26", "-2 * (m3 * x_C3 * gamma_13 + m4 * x_C4 * gamma_12)", "velocity_matrix"),
    ("E7", "b27", "-(m3 * x_C3 * gamma_13 + m4 * x_C4 * gamma_12)", "velocity_matrix"),
    ("E7", "b35", "(m3 * x_C3 + m4 * L2) * gamma_13 + m4 * x_C4 * gamma_13", "velocity_matrix"),
    (
        "E8",
        "velocity_products",
        "[qd1 * qd1, qd1 * qd2, qd1 * qd3, qd1 * qd4, qd2 * qd2, qd2 * qd3, 0, qd3 * qd3, 0, 0]",
        "velocity_terms",
    ),
    ("E9", "b45", "m4 * x_C4 * (gamma_11 + gamma_12 + x_C4)", "velocity_matrix"),
    ("E10", "G11", "m2 * alpha_11 + m3 * r3_12 + m4 * r4_12", "gravity_matrix"),
    (
        "E11",
        "g2",
        "-(m1 * alpha_21 + m2 * (beta_21 + alpha_22) + m4 * (beta_21 + beta_22 + alpha_23))",
        "gravity_matrix",
    ),
    ("E12", "a_1", "-beta_11 - beta_12 - beta_13", "ground_force_map"),
    (
        "E13",
        "Q1",
        "I1b * (alpha0 + cross(alpha0, W1)) + cross(alpha0, I1b * (alpha0 + W1)) - I1b * cross(alpha0, alpha0 + W1) + cross(W1, I1b * alpha0) - I1b * cross(W1, alpha0)",
        "body_motion_terms",
    ),
    (
        "E14",
        "Q4",
        "I4b * (alpha0 + cross(omega0, W4)) + cross(omega0, I4b * (omega0 + W4)) - I4b * cross(omega0, omega0 + W4) + cross(W4, I3b * omega0) - I3b * cross(W4, omega0)",
        "body_motion_terms",
    ),
    (
        "E15",
        "d1",
        "-Q1 - Q2 - Q3 - Q4 - m1 * cross(r1, p1) - m2 * cross(r2, p2) - m3 * cross(r3, p4) - m4 * cross(r4, p4)",
        "body_motion_terms",
    ),
];

const STATES: usize = 300;

#[test]
fn every_printed_error_fails_and_its_correction_passes() {
    let spec = wright();
    let settings = Settings::new(STATES, 42);
    let corrected = check(&spec, Form::Paper, &settings).expect("the spec checks").outputs;
    let error_of = |results: &[OutputCheck], name: &str| {
        results
            .iter()
            .find(|r| r.name == name)
            .and_then(|r| r.error())
            .unwrap_or_else(|| panic!("{name} has a reference"))
    };
    eprintln!("{:<5} {:<18} {:<20} {:>12} {:>12}", "id", "formula", "output", "printed", "corrected");
    let mut wrong = Vec::new();
    for &(id, def, printed, output) in PRINTED {
        let variant = spec.with_formula(def, printed).unwrap_or_else(|e| panic!("{id} {def}: {e}"));
        let before =
            error_of(&check(&variant, Form::Paper, &settings).expect("the variant checks").outputs, output);
        let after = error_of(&corrected, output);
        eprintln!("{id:<5} {def:<18} {output:<20} {before:>12.3e} {after:>12.3e}");
        if before <= 1e-3 || after > 1e-10 {
            wrong.push(format!("{id} {def}: printed {before:.3e}, corrected {after:.3e}"));
        }
    }
    assert!(wrong.is_empty(), "errata not borne out: {wrong:#?}");
}

#[test]
fn block_structure_needs_the_papers_simplifications() {
    // h12 = h13 = h14 = 0 holds because every centre of mass lies on its link's axis (in the
    // plane of links 2-4) and the inertias are diagonal in the link frames. Move link 3's centre
    // of mass off the plane, or give it a product of inertia, and the coupling appears.
    use leg_codegen::validate::reference::Chain;
    let spec = wright();
    let q = [0.3, 0.7, -1.1, 0.4];
    let coupling = |chain: &Chain| {
        let h = chain.mass_matrix(&q);
        h[(0, 1)].abs().max(h[(0, 2)].abs()).max(h[(0, 3)].abs())
    };
    let paper = Chain::from_spec(&spec);
    let mut off_axis = paper.clone();
    off_axis.links[2].com.z = 0.02;
    let mut product = paper.clone();
    product.links[2].inertia[(0, 2)] = 0.001;
    product.links[2].inertia[(2, 0)] = 0.001;
    let (a, b, c) = (coupling(&paper), coupling(&off_axis), coupling(&product));
    eprintln!(
        "max |h1j|, j > 1: paper leg {a:.3e}, centre of mass 2 cm off the plane {b:.3e}, I3,13 = 0.001: {c:.3e}"
    );
    assert!(a < 1e-16 && b > 1e-4 && c > 1e-4);
}
