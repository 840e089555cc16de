// A spec with a matrix shape error: the macro reports it with the YAML file, line and column.
leg_derive::leg_kernel!(spec = "../../../../leg-derive/tests/ui/specs/matrix_shape.yaml");

fn main() {}
