// A spec with a wrong arity error: the macro reports it with the YAML file, line and column.
leg_derive::leg_kernel!(spec = "../../../../leg-derive/tests/ui/specs/wrong_arity.yaml");

fn main() {}
