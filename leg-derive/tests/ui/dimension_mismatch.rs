// A spec with a dimension mismatch error: the macro reports it with the YAML file, line and column.
leg_derive::leg_kernel!(spec = "../../../../leg-derive/tests/ui/specs/dimension_mismatch.yaml");

fn main() {}
