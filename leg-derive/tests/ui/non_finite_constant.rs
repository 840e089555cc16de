// A spec with a non finite constant error: the macro reports it with the YAML file, line and column.
leg_derive::leg_kernel!(spec = "../../../../leg-derive/tests/ui/specs/non_finite_constant.yaml");

fn main() {}
