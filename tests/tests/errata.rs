//! Evidence for docs/errata.md. Each printed formula of the paper, put back into the spec in
//! place of the corrected one, against the Newton–Euler reference: the printed form must fail
//! (residual > 1e-6 of the output's scale, ten thousand times the tolerance a correct form is
//! held to: a few printed terms are small with the spec's values, the K3 of b14 is
//! 2(I4,11 − I4,22) S C with I4,11 − I4,22 = −1.5e-4 kg·m²) and the corrected form pass
//! (≤ 1e-10). The spec is taken with L3 = 0.26 m instead of its 0.30: with L2 = L3 the paper's
//! L2-for-L3 slips (h23, b35) change no number. Where a row
//! corrects several things, each part left as printed must fail on its own too, so that no
//! part of a correction is idle. Forms the sheet calls correct as printed (read through the
//! OCR's symbol substitutions) must pass. `cargo test -p leg-tests --test errata -- --nocapture`
//! prints the figures the sheet quotes.

use leg_codegen::validate::check::{OutputCheck, Settings, check};
use leg_tests::wright;

/// (erratum id, what is left as printed, definition, the printed form in the spec's names, the
/// output that shows it). An id's first entry is the whole printed form; the others, one part.
const PRINTED: &[(&str, &str, &str, &str, &str)] = &[
    (
        "E1",
        "gravity along E2",
        "gravity_direction",
        "[dot(A01 * [0, 1, 0], e13), dot(A01 * [0, 1, 0], e11), dot(A01 * [0, 1, 0], e12)]",
        "gravity_terms",
    ),
    (
        "E4",
        "eq 7 as printed",
        "tau_2",
        "Ldot2 + Ldot3 + Ldot4 + cross(xc2, m2 * (ac2 - gvec)) + cross(x2 + xc3, m3 * (ac3 - gvec)) + cross(x2 + x3 + x4, m3 * (ac4 - gvec)) + cross(x2 + x3 + x4, fg)",
        "joint_wrenches",
    ),
    (
        "E4",
        "x4 for x_C4 only",
        "tau_2",
        "Ldot2 + Ldot3 + Ldot4 + cross(xc2, m2 * (ac2 - gvec)) + cross(x2 + xc3, m3 * (ac3 - gvec)) + cross(x2 + x3 + x4, m4 * (ac4 - gvec)) - cross(x2 + x3 + x4, fg)",
        "joint_wrenches",
    ),
    (
        "E4",
        "m3, G3 for m4, G4 only",
        "tau_2",
        "Ldot2 + Ldot3 + Ldot4 + cross(xc2, m2 * (ac2 - gvec)) + cross(x2 + xc3, m3 * (ac3 - gvec)) + cross(x2 + x3 + xc4, m3 * (ac4 - gvec)) - cross(x2 + x3 + x4, fg)",
        "joint_wrenches",
    ),
    (
        "E4",
        "+F_G only",
        "tau_2",
        "Ldot2 + Ldot3 + Ldot4 + cross(xc2, m2 * (ac2 - gvec)) + cross(x2 + xc3, m3 * (ac3 - gvec)) + cross(x2 + x3 + xc4, m4 * (ac4 - gvec)) + cross(x2 + x3 + x4, fg)",
        "joint_wrenches",
    ),
    ("E10", "F_G in body components", "F_G", "fg", "ground_torques_body"),
    (
        "E11",
        "the printed 7 products",
        "velocity_products",
        "[qd1 * qd1, qd1 * qd2, qd1 * qd3, qd1 * qd4, qd2 * qd2, qd2 * qd3, 0, qd3 * qd3, 0, 0]",
        "velocity_terms",
    ),
    ("E14", "α22 as a second α21", "alpha_22", "x_C2 * C2", "gravity_matrix"),
    (
        "E17",
        "h11 as printed",
        "h11",
        "I1_11 + I1_11 * C2.powi(2) + I1_22 * S2.powi(2) + m1 * alpha_11.powi(2) + I2_11 * C23.powi(2) + I2_22 * S23.powi(2) + m3 * (beta_11 + alpha_12).powi(2) + I3_11 * C234.powi(2) + I4_22 * S234.powi(2) + m4 * (beta_11 + beta_12 + alpha_13).powi(2)",
        "mass_matrix",
    ),
    (
        "E18",
        "h22 as printed",
        "h22",
        "J1 + m1 * (L1.powi(2) + 2 * x_C1 * gamma_23) + m4 * (L2.powi(2) + L3.powi(2) + 2 * (L3 * gamma_23 + x_C4 * (gamma_22 + gamma_21)))",
        "mass_matrix",
    ),
    (
        "E18",
        "J1 for J3 only",
        "h22",
        "J1 + m3 * (L2.powi(2) + 2 * x_C3 * gamma_23) + m4 * (L2.powi(2) + L3.powi(2) + 2 * (L3 * gamma_23 + x_C4 * (gamma_22 + gamma_21)))",
        "mass_matrix",
    ),
    (
        "E18",
        "m1, L1, x_C1 for m3, L2, x_C3 only",
        "h22",
        "J3 + m1 * (L1.powi(2) + 2 * x_C1 * gamma_23) + m4 * (L2.powi(2) + L3.powi(2) + 2 * (L3 * gamma_23 + x_C4 * (gamma_22 + gamma_21)))",
        "mass_matrix",
    ),
    (
        "E19",
        "h23 as printed",
        "h23",
        "J2 + m4 * L2.powi(2) + (m1 * x_C1 + m4 * L3) * gamma_23 + m4 * x_C4 * (2 * gamma_21 + gamma_22)",
        "mass_matrix",
    ),
    (
        "E19",
        "L2 for L3 only",
        "h23",
        "J2 + m4 * L2.powi(2) + (m3 * x_C3 + m4 * L3) * gamma_23 + m4 * x_C4 * (2 * gamma_21 + gamma_22)",
        "mass_matrix",
    ),
    (
        "E19",
        "m1 x_C1 for m3 x_C3 only",
        "h23",
        "J2 + m4 * L3.powi(2) + (m1 * x_C1 + m4 * L3) * gamma_23 + m4 * x_C4 * (2 * gamma_21 + gamma_22)",
        "mass_matrix",
    ),
    ("E20", "h24 as printed", "h24", "J1 + m4 * x_C4 * (gamma_22 + gamma_23)", "mass_matrix"),
    (
        "E22",
        "b12 as printed",
        "b12",
        "K1 + K2 + K3 + 2 * m2 * alpha_11 * alpha_21 + 2 * m1 * (beta_11 + alpha_12) * (beta_21 + alpha_22) + 2 * m4 * (beta_11 + beta_12 + alpha_13) * (beta_21 + beta_22 + alpha_23)",
        "velocity_matrix",
    ),
    (
        "E22",
        "+K only",
        "b12",
        "K1 + K2 + K3 + 2 * m2 * alpha_11 * alpha_21 + 2 * m3 * (beta_11 + alpha_12) * (beta_21 + alpha_22) + 2 * m4 * (beta_11 + beta_12 + alpha_13) * (beta_21 + beta_22 + alpha_23)",
        "velocity_matrix",
    ),
    (
        "E22",
        "m1 for m3 only",
        "b12",
        "-(K1 + K2 + K3) + 2 * m2 * alpha_11 * alpha_21 + 2 * m1 * (beta_11 + alpha_12) * (beta_21 + alpha_22) + 2 * m4 * (beta_11 + beta_12 + alpha_13) * (beta_21 + beta_22 + alpha_23)",
        "velocity_matrix",
    ),
    (
        "E23",
        "b13 as printed",
        "b13",
        "K2 + K3 + 2 * m3 * (beta_11 + alpha_12) * alpha_22 + 2 * m4 * (beta_11 + beta_12 + alpha_13) * (beta_22 + alpha_23)",
        "velocity_matrix",
    ),
    (
        "E24",
        "b14 as printed",
        "b14",
        "K3 + 2 * m4 * (beta_11 + beta_12 + alpha_13) * alpha_22",
        "velocity_matrix",
    ),
    ("E24", "+K3 only", "b14", "K3 + 2 * m4 * (beta_11 + beta_12 + alpha_13) * alpha_23", "velocity_matrix"),
    (
        "E24",
        "α22 for α23 only",
        "b14",
        "-K3 + 2 * m4 * (beta_11 + beta_12 + alpha_13) * alpha_22",
        "velocity_matrix",
    ),
    (
        "E25",
        "¼ as the OCR shows",
        "b21",
        "(K1 + K2 + K3) / 4 - m2 * alpha_11 * alpha_21 - m3 * (beta_11 + alpha_12) * (beta_21 + alpha_22) - m4 * (beta_11 + beta_12 + alpha_13) * (beta_21 + beta_22 + alpha_23)",
        "velocity_matrix",
    ),
    (
        "E26",
        "⅕ as the OCR shows",
        "b31",
        "(K2 + K3) / 5 - m3 * (beta_11 + alpha_12) * alpha_22 - m4 * (beta_11 + beta_12 + alpha_13) * (beta_22 + alpha_23)",
        "velocity_matrix",
    ),
    ("E27", "b26 as printed", "b26", "-2 * (m3 * x_C3 * gamma_13 + m4 * x_C4 * gamma_12)", "velocity_matrix"),
    ("E27", "b27 as printed", "b27", "-(m3 * x_C3 * gamma_13 + m4 * x_C4 * gamma_12)", "velocity_matrix"),
    (
        "E28",
        "b35 as printed",
        "b35",
        "(m3 * x_C3 + m4 * L2) * gamma_13 + m4 * x_C4 * gamma_13",
        "velocity_matrix",
    ),
    (
        "E28",
        "L2 for L3 only",
        "b35",
        "(m3 * x_C3 + m4 * L2) * gamma_13 + m4 * x_C4 * gamma_12",
        "velocity_matrix",
    ),
    (
        "E28",
        "γ13 for γ12 only",
        "b35",
        "(m3 * x_C3 + m4 * L3) * gamma_13 + m4 * x_C4 * gamma_13",
        "velocity_matrix",
    ),
    ("E29", "b45 as printed", "b45", "m4 * x_C4 * (gamma_11 + gamma_12 + x_C4)", "velocity_matrix"),
    ("E30", "b46 as printed", "b46", "2 * m4 * x_C4 * (gamma_11 + gamma_12 + x_C4)", "velocity_matrix"),
    ("E31", "b47 as printed", "b47", "m4 * x_C4 * (gamma_11 + gamma_12 + x_C4)", "velocity_matrix"),
    ("E32", "a1 as printed", "a_1", "-beta_11 - beta_12 - beta_13", "ground_force_map"),
    (
        "E34",
        "g1 in row 1",
        "gravity_matrix",
        "[[g1, 0, 0], [0, g1, g2], [0, g3, g4], [0, g5, g6]]",
        "gravity_matrix",
    ),
    (
        "E35",
        "g1 as printed",
        "g1",
        "m2 * alpha_11 + m2 * (beta_11 + alpha_12) + m4 * (beta_11 + beta_12 + alpha_13)",
        "gravity_matrix",
    ),
    (
        "E36",
        "g2 as printed",
        "g2",
        "-m1 * alpha_21 - m2 * (beta_21 + alpha_22) - m4 * (beta_21 + beta_22 + alpha_23)",
        "gravity_matrix",
    ),
    ("E37", "g4 as printed", "g4", "-m2 * alpha_22 - m4 * (beta_22 + alpha_23)", "gravity_matrix"),
    ("E38", "g5 as printed", "g5", "m4 * alpha_21", "gravity_matrix"),
    (
        "E39",
        "eq 31: ω0 in every slot",
        "Q1",
        "I1b * (omega0 + cross(omega0, W1)) + cross(omega0, I1b * (omega0 + W1)) - I1b * cross(omega0, omega0 + W1) + cross(W1, I1b * omega0) - I1b * cross(W1, omega0)",
        "body_motion_terms",
    ),
    (
        "E39",
        "eq 32: α0 in every slot",
        "Q2",
        "I2b * (alpha0 + cross(alpha0, W2)) + cross(alpha0, I2b * (alpha0 + W2)) - I2b * cross(alpha0, alpha0 + W2) + cross(W2, I2b * alpha0) - I2b * cross(W2, alpha0)",
        "body_motion_terms",
    ),
    (
        "E39",
        "eq 33: ω0 in every slot",
        "Q3",
        "I3b * (omega0 + cross(omega0, W3)) + cross(omega0, I3b * (omega0 + W3)) - I3b * cross(omega0, omega0 + W3) + cross(W3, I3b * omega0) - I3b * cross(W3, omega0)",
        "body_motion_terms",
    ),
    (
        "E39",
        "eq 34: ω0 in every slot",
        "Q4",
        "I4b * (omega0 + cross(omega0, W4)) + cross(omega0, I4b * (omega0 + W4)) - I4b * cross(omega0, omega0 + W4) + cross(W4, I4b * omega0) - I4b * cross(W4, omega0)",
        "body_motion_terms",
    ),
    (
        "E40",
        "eq 34: I3 in the last bracket",
        "Q4",
        "I4b * (alpha0 + cross(omega0, W4)) + cross(omega0, I4b * (omega0 + W4)) - I4b * cross(omega0, omega0 + W4) + cross(W4, I3b * omega0) - I3b * cross(W4, omega0)",
        "body_motion_terms",
    ),
    (
        "E41",
        "eq 35: p4 for link 3",
        "d1",
        "-Q1 - Q2 - Q3 - Q4 - m1 * cross(r1, p1) - m2 * cross(r2, p2) - m3 * cross(r3, p4) - m4 * cross(r4, p4)",
        "body_motion_terms",
    ),
    (
        "E42",
        "eq 42 as printed",
        "foot_position",
        "transpose(A10) * ([L1, 0, 0] + transpose(A21) * [L2, 0, 0] + transpose(A21) * transpose(A32) * transpose(A32) * transpose(A32) * transpose(A43) * [L4, 0, 0])",
        "foot_position",
    ),
];

/// Forms the sheet says are correct as printed, read through the OCR's substitutions, where
/// the spec writes them otherwise: (id or equation, what, definition, form, output).
const AS_PRINTED: &[(&str, &str, &str, &str, &str)] = &[
    (
        "E12",
        "eq 18's n, expanded",
        "gravity_direction",
        "[cos(q1) * sin(theta) - sin(q1) * sin(phi) * cos(theta), cos(phi) * cos(theta), sin(q1) * sin(theta) + cos(q1) * sin(phi) * cos(theta)]",
        "gravity_terms",
    ),
    ("E21", "h44 = I4,33 + m4 x_C4²", "h44", "I4_33 + m4 * x_C4.powi(2)", "mass_matrix"),
    (
        "eq 8",
        "τ1 as printed",
        "tau_1",
        "Ldot1 + Ldot2 + Ldot3 + Ldot4 + cross(xc1, m1 * (ac1 - gvec)) + cross(x1 + xc2, m2 * (ac2 - gvec)) + cross(x1 + x2 + xc3, m3 * (ac3 - gvec)) + cross(x1 + x2 + x3 + xc4, m4 * (ac4 - gvec)) - cross(x1 + x2 + x3 + x4, fg)",
        "shoulder_torque",
    ),
    (
        "eqs 2, 4",
        "τ_i as the moment recursion",
        "tau_3",
        "Ldot3 + cross(xc3, F3) + tau_4 + cross(x3 - xc3, F4)",
        "joint_wrenches",
    ),
    (
        "eq 41",
        "L1 e11 + L2 e21 + L3 e31 + L4 e41",
        "foot_position",
        "L1 * e11 + L2 * e21 + L3 * e31 + L4 * e41",
        "foot_position",
    ),
];

const STATES: usize = 300;

/// The paper's leg with a shank shorter than the thigh, so that L2 and L3 differ.
fn unequal_links() -> leg_codegen::Spec {
    wright().with_parameter("L3", 0.26).expect("L3 is a parameter")
}

fn error_of(results: &[OutputCheck], name: &str) -> f64 {
    results
        .iter()
        .find(|r| r.name == name)
        .and_then(|r| r.error())
        .unwrap_or_else(|| panic!("{name} has a reference"))
}

#[test]
fn every_printed_error_fails_and_its_correction_passes() {
    let spec = unequal_links();
    let settings = Settings::new(STATES, 42);
    let corrected = check(&spec, &leg_codegen::Options::paper(), &settings).expect("the spec checks").outputs;
    eprintln!("{:<5} {:<36} {:<18} {:>10} {:>10}", "id", "as printed", "output", "printed", "corrected");
    let mut wrong = Vec::new();
    for &(id, what, def, printed, output) in PRINTED {
        let variant = spec.with_formula(def, printed).unwrap_or_else(|e| panic!("{id} {def}: {e}"));
        let before = error_of(
            &check(&variant, &leg_codegen::Options::paper(), &settings).expect("the variant checks").outputs,
            output,
        );
        let after = error_of(&corrected, output);
        eprintln!("{id:<5} {what:<36} {output:<18} {before:>10.2e} {after:>10.2e}");
        if before <= 1e-6 || after > 1e-10 {
            wrong.push(format!("{id} {what}: printed {before:.3e}, corrected {after:.3e}"));
        }
    }
    assert!(wrong.is_empty(), "errata not borne out: {wrong:#?}");
}

#[test]
fn forms_correct_as_printed_pass() {
    let spec = unequal_links();
    let settings = Settings::new(STATES, 43);
    let mut wrong = Vec::new();
    for &(id, what, def, form, output) in AS_PRINTED {
        let variant = spec.with_formula(def, form).unwrap_or_else(|e| panic!("{id} {def}: {e}"));
        let e = error_of(
            &check(&variant, &leg_codegen::Options::paper(), &settings).expect("the variant checks").outputs,
            output,
        );
        eprintln!("{id:<9} {what:<36} {output:<18} {e:>10.2e}");
        if e > 1e-10 {
            wrong.push(format!("{id} {what}: {e:.3e}"));
        }
    }
    assert!(wrong.is_empty(), "forms called correct fail: {wrong:#?}");
}

#[test]
fn the_foot_angle_of_eq_43_is_relative_to_the_body() {
    // E45: the text calls n_d3 the cosine of the foot's global angle to the ground, but eq 43
    // sets cos(q2 + q3 + q4) = n_d3, the angle of e41 from e11 = e03 (the body's down axis).
    // On a level body the two agree; pitched by θ they differ.
    use leg_kernel::{Euler321, wright1999 as k};
    let q: [f64; 4] = [0.3, 0.7, -1.1, 0.4];
    let e41 = k::foot_frame(&q).map(|row| row[0]);
    let body_relative = k::foot_angle(&q).cos();
    for (theta, differs) in [(0.0, false), (0.3, true)] {
        // E3 (world down) in body components: the third column of A01.
        let a01 = k::body_rotation(&Euler321([0.0, theta, 0.0]));
        let down = [a01[0][2], a01[1][2], a01[2][2]];
        let global = (0..3).map(|i| e41[i] * down[i]).sum::<f64>();
        let gap = (global - body_relative).abs();
        eprintln!("θ = {theta}: cos(angle of e41 to world down) − cos(q2 + q3 + q4) = {gap:.3e}");
        assert_eq!(gap > 1e-3, differs, "θ = {theta}: {gap:e}");
        if !differs {
            assert!(gap < 1e-15);
        }
    }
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
